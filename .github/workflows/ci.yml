# On every push and pull request: the README's second command, `make test`, on Debian 12 (the
# packages come from the project's own script, which `make test` runs too).
name: ci
on:
  push:
  pull_request:
jobs:
  test:
    runs-on: ubuntu-22.04
    container: debian:12
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - name: Packages (the project's script; make itself among them)
        run: bash scripts/install-deps.sh --test
      - name: Run-cache key
        id: key
        run: bash scripts/ci-cache-key.sh >> "$GITHUB_OUTPUT"
      - uses: actions/cache@v4
        with:
          path: runs/cache
          key: ${{ steps.key.outputs.key }}-quick
      - name: Tests
        run: make test JOBS=2
      - name: Report page and figures
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: quick-figures
          path: |
            build/figures-out/index.html
            build/figures-out/REPORT.md
            build/figures-out/*.png
            build/figures-out/*.pdf
            build/figures-out/quick/
          if-no-files-found: warn

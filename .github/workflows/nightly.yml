# Every night (and on demand): the paper at its own scale, every outcome judged and every
# figure's measures compared with figures/reference/ (scripts/nightly.sh through make nightly).
# It fails when an outcome differs from paper_params/outcomes.toml or a figure drifts; REPORT.md,
# the report page and the figures are kept as artifacts either way.
name: nightly
on:
  schedule:
    - cron: "17 2 * * *"
  workflow_dispatch:
jobs:
  nightly:
    runs-on: ubuntu-22.04
    container: debian:12
    timeout-minutes: 300
    steps:
      - uses: actions/checkout@v4
      - name: Packages (the project's script)
        run: bash scripts/install-deps.sh
      - name: Run-cache key
        id: key
        run: bash scripts/ci-cache-key.sh >> "$GITHUB_OUTPUT"
      - uses: actions/cache@v4
        with:
          path: runs/cache
          key: ${{ steps.key.outputs.key }}-nightly
      - name: Nightly
        run: make nightly JOBS=2
      - name: Report, report page and figures
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: nightly-report
          path: |
            figures/out/REPORT.md
            figures/out/index.html
            figures/out/*.png
            figures/out/*.pdf
            figures/out/nightly/
          if-no-files-found: warn

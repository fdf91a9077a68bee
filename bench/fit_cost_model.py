#!/usr/bin/python3
"""The cost model of granseg-figure plan (figures/pipeline/plan.cpp, docs/performance.md), fitted
to the complete runs of a run cache: each run's own wall time (/parameters/wall_seconds, one core)
against its particle-windows N * duration / (t_minupdate / 2) and its events, the events per
particle per simulated second fitted as exp(a + b C). Prints the constants and how far the model
falls from the measured times.

usage: bench/fit_cost_model.py [CACHE-DIR]   (default runs/cache)
"""
import glob
import os
import sys
import tomllib

import h5py
import numpy as np

cache = sys.argv[1] if len(sys.argv) > 1 else "runs/cache"
rows = []
for path in glob.glob(os.path.join(cache, "*.h5")):
    try:
        with h5py.File(path, "r") as f:
            p = f["parameters"].attrs
            if int(p.get("complete", 0)) != 1 or "wall_seconds" not in p:
                continue
            text = p["scene"]
            scene = tomllib.loads(text.decode() if isinstance(text, bytes) else text)
            n = scene["species"]["c"]["count"] + scene["species"]["p"]["count"]
            t = scene["timing"]
            rows.append((n, t["duration"], t["t_minupdate"], float(p["compacity"]), float(p["wall_seconds"]),
                         float(f["observables/events/value"][-1])))
    except (OSError, KeyError, ValueError):
        continue
if len(rows) < 10:
    sys.exit(f"{cache}: {len(rows)} complete runs, too few to fit")
n, duration, t_minupdate, c, wall, events = (np.array(col) for col in zip(*rows))
particle_windows = n * duration / (t_minupdate / 2)
rate = events / (n * duration)
a, b = np.linalg.lstsq(np.vstack([np.ones_like(c), c]).T, np.log(rate), rcond=None)[0]
predicted_events = n * duration * np.exp(a + b * c)
design = np.vstack([particle_windows, predicted_events]).T
# Relative least squares: every run counts alike, a short one as much as a long one.
per_window, per_event = np.linalg.lstsq(design / wall[:, None], np.ones_like(wall), rcond=None)[0]
ratio = wall / (design @ [per_window, per_event])
print(f"{len(rows)} runs, C = {c.min():.2f}-{c.max():.2f}, N = {n.min():.0f}-{n.max():.0f}")
print(f"kSecondsPerParticleWindow = {per_window:.3g}  kSecondsPerEvent = {per_event:.3g}")
print(f"events per particle per s = exp({a:.4g} + {b:.4g} C)")
print("measured / estimated: median %.2f, 5-95 %% %.2f-%.2f, outside a factor 2: %d of %d"
      % (np.median(ratio), *np.percentile(ratio, [5, 95]), int(((ratio > 2) | (ratio < 0.5)).sum()), len(ratio)))

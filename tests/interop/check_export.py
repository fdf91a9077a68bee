"""granseg export's files read by the real clients, against the run file as h5py reads it, in
the export's default length unit (mm: positions, radii and box x 1e3, velocities in mm/s).
usage: check_export.py RUN.h5 DUMP DATA XYZ STRIDE
  DUMP: `granseg export RUN.h5 --format lammps-dump --frames 0::STRIDE`, read by MDAnalysis with
  DATA: `granseg export RUN.h5 --format lammps-data` as its topology (the masses) and
        dt = t_takedata * STRIDE (MDAnalysis's time is frame x dt)
  XYZ:  `granseg export RUN.h5 --format extxyz`, every frame, read by ASE (if installed): its
        positions, velocities (get_velocities) and masses (get_masses)
Exit 0 when both agree with the run file; 1 with the first disagreement named."""
import sys
import warnings

import h5py
import numpy as np

warnings.filterwarnings("ignore")  # MDAnalysis's deprecation notes about its own imports


def fail(what):
    print(f"export: {what}")
    sys.exit(1)


MM = 1e3  # the export's default length unit, per metre


def main(run_path, dump_path, data_path, xyz_path, stride):
    with h5py.File(run_path, "r") as f:
        positions = f["particles/all/position/value"][()] * MM
        velocities = f["particles/all/velocity/value"][()] * MM
        steps = f["particles/all/position/step"][()]
        times = f["particles/all/position/time"][()]
        species = f["particles/all/species"][()]
        radius = f["particles/all/radius"][()] * MM
        mass = f["particles/all/mass"][()]
        edges = f["particles/all/box/edges"][()] * MM
    frames, n, _ = positions.shape
    t_takedata = times[1] / steps[1]

    import MDAnalysis as mda

    u = mda.Universe(data_path, dump_path, format="LAMMPSDUMP", dt=t_takedata * stride)
    chosen = list(range(0, frames, stride))
    if u.trajectory.n_frames != len(chosen) or u.atoms.n_atoms != n:
        fail(f"MDAnalysis: {u.trajectory.n_frames} frames of {u.atoms.n_atoms}, expected {len(chosen)} of {n}")
    types = np.array([int(t) for t in u.atoms.types])
    if not np.array_equal(types, np.where(species == 0, 1, 2)):
        fail("MDAnalysis: atom types are not c = 1, p = 2 in particle order")
    if not np.array_equal(u.atoms.masses, mass):
        fail(f"MDAnalysis: masses {np.unique(u.atoms.masses)} are not the run's {np.unique(mass)} kg")
    for ts, k in zip(u.trajectory, chosen):
        if ts.data.get("step") != steps[k]:
            fail(f"MDAnalysis: frame {ts.frame} has step {ts.data.get('step')}, stored frame {k} has {steps[k]}")
        if not np.isclose(ts.time, times[k], rtol=1e-12, atol=1e-12):
            fail(f"MDAnalysis: frame {ts.frame} at time {ts.time}, stored frame {k} at {times[k]} s")
        if not np.allclose(ts.velocities[:, :2], velocities[k], rtol=4 * np.finfo(np.float32).eps, atol=1e-30):
            fail(f"MDAnalysis: velocities of stored frame {k} are not the run's (mm/s)")
        # MDAnalysis keeps float32 coordinates and moves the box's lower corner to the origin
        # (the dump's z runs from -R to R around the disks' z = 0).
        tolerance = 4 * np.finfo(np.float32).eps * max(edges)
        if not np.allclose(ts.positions[:, :2], positions[k], rtol=0, atol=tolerance):
            fail(f"MDAnalysis: positions of stored frame {k} differ by {np.abs(ts.positions[:, :2] - positions[k]).max()} mm")
        if not np.allclose(ts.dimensions[:2], edges, rtol=4 * np.finfo(np.float32).eps):
            fail(f"MDAnalysis: box {ts.dimensions[:2]} against the run's {edges}")
    print(f"MDAnalysis {mda.__version__}: {len(chosen)} frames of {n} particles, positions, velocities and box to "
          "float32 round-off, masses exact, time from dt")

    try:
        import ase
        import ase.io
    except ImportError:
        print("ASE: not installed, extended XYZ not checked")
        return
    atoms = ase.io.read(xyz_path, index=":")
    if len(atoms) != frames:
        fail(f"ASE: {len(atoms)} frames, expected {frames}")
    for k, a in enumerate(atoms):
        if len(a) != n:
            fail(f"ASE: frame {k} has {len(a)} particles, expected {n}")
        # %.17g text: the doubles come back exactly.
        if not np.array_equal(a.positions[:, :2], positions[k]) or not np.array_equal(a.arrays["vel"][:, :2], velocities[k]):
            fail(f"ASE: positions or velocities of frame {k} are not the run's")
        if not np.array_equal(a.arrays["radius"], radius) or not np.allclose(np.diag(a.cell)[:2], edges, rtol=0, atol=0):
            fail(f"ASE: radius or cell of frame {k} are not the run's")
        # ASE's own accessors: masses as written, velocities as momenta over masses.
        if not np.array_equal(a.get_masses(), mass):
            fail(f"ASE: get_masses() of frame {k} is not the run's masses")
        if not np.allclose(a.get_velocities()[:, :2], velocities[k], rtol=1e-14, atol=0):
            fail(f"ASE: get_velocities() of frame {k} is not the run's velocities")
        # ASE takes the species column for element symbols: c -> C, p -> P.
        if a.get_chemical_symbols() != ["C" if s == 0 else "P" for s in species]:
            fail(f"ASE: species of frame {k} are not the run's")
    print(f"ASE {ase.__version__}: {frames} frames of {n} particles, positions, velocities, masses, radii and cell")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], int(sys.argv[5]))

"""A run file read with h5py against the required layout of H5MD 1.1
(https://www.nongnu.org/h5md/h5md.html): the h5md group and its attributes, the particles
group's box, its time-dependent elements (step, time, value) and its time-independent ones.
usage: check_h5md.py RUN.h5; exit 0 when the file follows it, 1 with the first breach named."""
import sys

import h5py
import numpy as np


def fail(what):
    print(f"H5MD layout: {what}")
    sys.exit(1)


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def check_time_dependent(group, where, frames=None):
    for name in ("step", "value"):
        if name not in group or not isinstance(group[name], h5py.Dataset):
            fail(f"{where}: time-dependent element without the dataset '{name}'")
    step = group["step"][()]
    if not np.issubdtype(step.dtype, np.integer):
        fail(f"{where}/step: not integer ({step.dtype})")
    if step.ndim != 1 or step.shape[0] != group["value"].shape[0]:
        fail(f"{where}/step: shape {step.shape} against value {group['value'].shape}")
    if np.any(np.diff(step) <= 0):
        fail(f"{where}/step: not increasing")
    if "time" in group:
        time = group["time"][()]
        if time.shape != step.shape or not np.issubdtype(time.dtype, np.floating):
            fail(f"{where}/time: shape {time.shape} or type {time.dtype}")
    if frames is not None and step.shape[0] != frames:
        fail(f"{where}: {step.shape[0]} frames, the position has {frames}")
    return step.shape[0]


def main(path):
    f = h5py.File(path, "r")
    if "h5md" not in f:
        fail("no /h5md group")
    version = np.asarray(f["h5md"].attrs.get("version", []))
    if version.shape != (2,) or not np.issubdtype(version.dtype, np.integer) or list(version) != [1, 1]:
        fail(f"/h5md version attribute {version!r}, expected the integers [1, 1]")
    for group, attributes in (("author", ("name",)), ("creator", ("name", "version"))):
        if group not in f["h5md"]:
            fail(f"no /h5md/{group} group")
        for a in attributes:
            if a not in f["h5md"][group].attrs:
                fail(f"/h5md/{group} lacks the attribute '{a}'")
    if "particles" not in f or len(f["particles"]) == 0:
        fail("no /particles group with a particle group in it")
    for name, particles in f["particles"].items():
        where = f"/particles/{name}"
        if "box" not in particles:
            fail(f"{where}: no box group")
        box = particles["box"]
        dimension = box.attrs.get("dimension")
        if dimension is None or int(dimension) not in (1, 2, 3):
            fail(f"{where}/box: dimension attribute {dimension!r}")
        dimension = int(dimension)
        boundary = [text(b) for b in np.atleast_1d(box.attrs.get("boundary", []))]
        if len(boundary) != dimension or any(b not in ("periodic", "none") for b in boundary):
            fail(f"{where}/box: boundary {boundary!r}, expected {dimension} of 'periodic' or 'none'")
        if "edges" in box:
            edges = box["edges"]
            shape = edges["value"].shape[1:] if isinstance(edges, h5py.Group) else edges.shape
            if shape not in ((dimension,), (dimension, dimension)):
                fail(f"{where}/box/edges: shape {shape} for dimension {dimension}")
        elif "periodic" in boundary:
            fail(f"{where}/box: periodic without edges")
        if "position" not in particles:
            fail(f"{where}: no position")
        frames = check_time_dependent(particles["position"], where + "/position")
        value = particles["position"]["value"]
        if value.ndim != 3 or value.shape[2] != dimension:
            fail(f"{where}/position/value: shape {value.shape}, expected (frames, N, {dimension})")
        n = value.shape[1]
        for element in ("velocity",):
            if element in particles:
                check_time_dependent(particles[element], f"{where}/{element}", frames)
                if particles[element]["value"].shape != value.shape:
                    fail(f"{where}/{element}/value: shape against position's {value.shape}")
        for element in ("species", "mass", "radius"):
            if element in particles:
                data = particles[element]
                if isinstance(data, h5py.Group):
                    check_time_dependent(data, f"{where}/{element}")
                elif data.shape != (n,):
                    fail(f"{where}/{element}: shape {data.shape}, expected ({n},)")
        if "species" in particles and not np.issubdtype(particles["species"].dtype, np.integer):
            fail(f"{where}/species: H5MD wants integers, found {particles['species'].dtype}")
    for name, element in f.get("observables", {}).items():
        if isinstance(element, h5py.Group):
            check_time_dependent(element, f"/observables/{name}")
    print(f"H5MD 1.1 layout: ok ({path})")


if __name__ == "__main__":
    main(sys.argv[1])

#!/usr/bin/env python3
"""Writes a (possibly damaged) state file in the layout `triaxlab-cli run` writes
(*_particles.vtp, VTK XML PolyData, ascii), for the hostile-input corpus.

usage: mkvtp.py OUT.vtp [--n N] [--bad K:FIELD=VALUE ...] [--drop ARRAY ...]
                [--components ARRAY=C] [--platens BOTTOM TOP] [--segments K]
                [--segment-radius R] [--no-field-data] [--declare-points N]

--bad 3:x=nan sets the x coordinate of sphere 3; FIELD is x, y, z, radius or dx (displacement x).
"""
import argparse
import math
import random


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--n", type=int, default=200)
    p.add_argument("--bad", action="append", default=[])
    p.add_argument("--drop", action="append", default=[])
    p.add_argument("--components", action="append", default=[])
    p.add_argument("--platens", nargs=2, default=["0.0", "0.08"])
    p.add_argument("--segments", type=int, default=1)
    p.add_argument("--segment-radius", default="0.0193")
    p.add_argument("--no-field-data", action="store_true")
    p.add_argument("--declare-points", default=None)
    a = p.parse_args()

    rng = random.Random(7)
    n = a.n
    pos, rad, disp = [], [], []
    for i in range(n):
        r = 0.017 * math.sqrt(rng.random())
        t = 2 * math.pi * rng.random()
        z = 0.004 + 0.072 * rng.random()
        pos.append([r * math.cos(t), r * math.sin(t), z])
        rad.append(0.002 + 0.001 * rng.random())
        # a simple shear across an inclined plane: something for the band analysis to find
        s = 1e-4 if (z - 0.04) > 0.5 * pos[-1][0] else -1e-4
        disp.append([s, 0.0, -1e-5 * z])
    fields = {"x": (pos, 0), "y": (pos, 1), "z": (pos, 2), "dx": (disp, 0)}
    for b in a.bad:
        k, rest = b.split(":", 1)
        field, value = rest.split("=", 1)
        k = int(k)
        if field == "radius":
            rad[k] = value
        else:
            arr, c = fields[field]
            arr[k][c] = value
    comps = {"velocity": 3, "displacement": 3, "rotation": 3}
    for c in a.components:
        name, v = c.split("=")
        comps[name] = int(v)

    def fmt(v):
        if isinstance(v, str):
            return v
        return str(v) if isinstance(v, int) else repr(float(v))

    def array(name, values, components=1, kind="Float64"):
        if name in a.drop:
            return ""
        extra = f' NumberOfComponents="{components}"' if components != 1 else ""
        body = "\n".join(" ".join(fmt(x) for x in v) if isinstance(v, list) else fmt(v) for v in values)
        return f'<DataArray type="{kind}" Name="{name}"{extra} format="ascii">\n{body}\n</DataArray>\n'

    def vec(values, c):
        return [(v + [0.0] * c)[:c] for v in values]

    out = ['<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n<PolyData>\n']
    if not a.no_field_data:
        out.append("<FieldData>\n")
        out.append(f'<DataArray type="Float64" Name="platen_z" NumberOfTuples="2" format="ascii">\n{a.platens[0]} {a.platens[1]}\n</DataArray>\n')
        segs = " ".join([a.segment_radius] * a.segments)
        out.append(f'<DataArray type="Float64" Name="segment_radius" NumberOfTuples="{a.segments}" format="ascii">\n{segs}\n</DataArray>\n')
        out.append('<DataArray type="Int64" Name="step" NumberOfTuples="1" format="ascii">\n100\n</DataArray>\n')
        out.append("</FieldData>\n")
    declared = a.declare_points if a.declare_points is not None else str(n)
    out.append(f'<Piece NumberOfPoints="{declared}" NumberOfVerts="{n}">\n<PointData Scalars="radius">\n')
    out.append(array("radius", rad))
    out.append(array("velocity", vec([[0.0, 0.0, 0.0]] * n, comps["velocity"]), comps["velocity"]))
    out.append(array("displacement", vec(disp, comps["displacement"]), comps["displacement"]))
    out.append(array("rotation", vec([[0.0, 0.0, 0.0]] * n, comps["rotation"]), comps["rotation"]))
    out.append(array("contact_force", [0.0] * n))
    out.append("</PointData>\n<Points>\n")
    a.drop = [d for d in a.drop if d == "position"]
    out.append(array("position", pos, 3) if "position" not in a.drop else "")
    out.append("</Points>\n<Verts>\n")
    out.append(array("connectivity", list(range(n)), 1, "Int64"))
    out.append(array("offsets", list(range(1, n + 1)), 1, "Int64"))
    out.append("</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n")
    with open(a.out, "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    main()

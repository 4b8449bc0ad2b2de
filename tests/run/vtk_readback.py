"""Reads every file type flapsim writes for ParaView back with VTK's own readers and checks
what a ParaView user relies on (tests/run/vtk_readback_test.cpp runs it):

  run RUN_DIR   fields/flow.pvd (vtkXMLCollectionReader), each step's .vtm
                (vtkXMLMultiBlockDataReader) and .vts (vtkXMLStructuredGridReader): dims, the
                arrays, the sphere O-grid's seam closed (first and last azimuthal planes
                coincide), holes hidden (vtkGhostType = HIDDENPOINT on every iblank-0 point
                and on no other), iblank coded 0 hole / 1 field / 2 receiver.
  mesh MESH_DIR grids/grid.vtm, every grids/<block>.vts with its quality arrays, and
                grids/grid.xyz (vtkMultiBlockPLOT3DReader) holding the same points.

Prints one line per failed check and exits 1 if any failed.
"""
import json
import os
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy
import numpy as np

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def dims_of(grid):
    d = [0, 0, 0]
    grid.GetDimensions(d)
    return d


def points(grid):
    return vtk_to_numpy(grid.GetPoints().GetData())


def blocks_of(mb):
    out = {}
    for n in range(mb.GetNumberOfBlocks()):
        name = mb.GetMetaData(n).Get(vtk.vtkCompositeDataSet.NAME())
        out[name] = mb.GetBlock(n)
    return out


def read_vtm(path):
    r = vtk.vtkXMLMultiBlockDataReader()
    r.SetFileName(path)
    r.Update()
    return blocks_of(r.GetOutput())


def read_vts(path):
    r = vtk.vtkXMLStructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def check_run(d):
    summary = json.load(open(os.path.join(d, "summary.json")))
    dims = {k: v["dims"] for k, v in summary["inputs"]["blocks"].items()}
    pvd = os.path.join(d, "fields", "flow.pvd")
    # VTK 9.1 as Debian wraps it has no .pvd reader class (vtkXMLCollectionReader is not
    # wrapped; ParaView's vtkPVDReader is ParaView's): VTK's XML parser reads the collection,
    # vtkXMLGenericDataObjectReader each data set it lists, as ParaView's reader does.
    xp = vtk.vtkXMLDataParser()
    xp.SetFileName(pvd)
    check(xp.Parse() == 1, f"{pvd}: VTK's XML parser rejects it")
    root = xp.GetRootElement()
    check(root.GetAttribute("type") == "Collection", f"{pvd}: not a VTK Collection file")
    col = root.FindNestedElementWithName("Collection")
    sets = [col.GetNestedElement(n) for n in range(col.GetNumberOfNestedElements())]
    files = [e.GetAttribute("file") for e in sets if e.GetName() == "DataSet"]
    times = [float(e.GetAttribute("timestep")) for e in sets if e.GetName() == "DataSet"]
    check(len(files) >= 1, f"{pvd}: no data sets")
    check(times == sorted(times), f"{pvd}: time steps {times} not increasing")
    for f in files:
        r = vtk.vtkXMLGenericDataObjectReader()
        r.SetFileName(os.path.join(d, "fields", f))
        r.Update()
        out = r.GetOutput()
        check(out is not None and out.IsA("vtkMultiBlockDataSet"), f"{f} (listed in flow.pvd) does not read as multi-block data")
    for f in files:
        blocks = read_vtm(os.path.join(d, "fields", f))
        check(set(blocks) == set(dims), f"{f}: blocks {sorted(blocks)}, the summary has {sorted(dims)}")
        for name, g in blocks.items():
            check(g is not None and g.IsA("vtkStructuredGrid"), f"{f}: block {name} is not a structured grid")
            pd = g.GetPointData()
            for a in ("p", "velocity", "vorticity", "Q", "iblank", "vtkGhostType"):
                check(pd.GetArray(a) is not None, f"{f}/{name}: no point array {a}")
            gt = pd.GetArray("vtkGhostType")
            check(gt.GetDataType() == vtk.VTK_UNSIGNED_CHAR, f"{f}/{name}: vtkGhostType is not unsigned char")
            ib = vtk_to_numpy(pd.GetArray("iblank"))
            ghost = vtk_to_numpy(gt)
            check(set(np.unique(ib)) <= {0.0, 1.0, 2.0}, f"{f}/{name}: iblank values {np.unique(ib)} outside 0/1/2")
            hole = ib == 0
            check(np.all(ghost[hole] == vtk.vtkDataSetAttributes.HIDDENPOINT), f"{f}/{name}: a hole without HIDDENPOINT")
            check(np.all(ghost[~hole] == 0), f"{f}/{name}: a field or receiver point is hidden")
            vis = np.array([g.IsPointVisible(i) for i in range(g.GetNumberOfPoints())])
            check(np.array_equal(vis == 0, hole), f"{f}/{name}: VTK's visibility differs from the holes")
            n = dims_of(g)
            if name == "ball":   # the sphere O-grid: i azimuth (periodic), written with its seam plane
                seam = [dims[name][0] + 1] + dims[name][1:]   # the solver's nodes plus the seam plane
                check(n == seam, f"{f}/{name}: dims {n}, the solver's nodes with the seam plane {seam}")
                x = points(g).reshape(n[2], n[1], n[0], 3)
                gap = np.abs(x[:, :, 0, :] - x[:, :, -1, :]).max()
                check(gap < 1e-12, f"{f}/{name}: seam open, first and last azimuthal planes {gap} apart")
                p = vtk_to_numpy(pd.GetArray("p")).reshape(n[2], n[1], n[0])
                check(np.array_equal(p[:, :, 0], p[:, :, -1]), f"{f}/{name}: p differs across the seam")
            else:
                check(n == dims[name], f"{f}/{name}: dims {n}, the summary's {dims[name]}")
    # The last step's holes and receivers, each solver node once (the seam plane repeats i = 0).
    holes = recv = 0
    for name, g in read_vtm(os.path.join(d, "fields", files[-1])).items():
        n = dims_of(g)
        ib = vtk_to_numpy(g.GetPointData().GetArray("iblank")).reshape(n[2], n[1], n[0])
        if name == "ball":
            ib = ib[:, :, :-1]
        holes += int((ib == 0).sum())
        recv += int((ib == 2).sum())
    check(holes == summary["results"]["holes"], f"{holes} hole points written, the summary has {summary['results']['holes']}")
    check(holes > 0, "the sphere case has no hole points (the check of hidden holes would test nothing)")
    check(recv == summary["results"]["receivers"], f"{recv} receiver points written, the summary has {summary['results']['receivers']}")


def check_mesh(d):
    g = os.path.join(d, "grids")
    blocks = read_vtm(os.path.join(g, "grid.vtm"))
    summary = json.load(open(os.path.join(d, "summary.json")))
    names = [b["name"] for b in summary["blocks"]]
    check(list(blocks) == names, f"grid.vtm blocks {list(blocks)}, the summary's {names}")
    p3 = vtk.vtkMultiBlockPLOT3DReader()
    p3.SetXYZFileName(os.path.join(g, "grid.xyz"))
    p3.SetBinaryFile(1)
    p3.SetMultiGrid(1)
    p3.SetDoublePrecision(1)
    p3.SetHasByteCount(1)
    p3.SetIBlanking(0)
    p3.SetByteOrderToLittleEndian()
    p3.Update()
    plot3d = p3.GetOutput()
    check(plot3d.GetNumberOfBlocks() == len(names), f"grid.xyz: {plot3d.GetNumberOfBlocks()} blocks, {len(names)} expected")
    for n, b in enumerate(summary["blocks"]):
        v = read_vts(os.path.join(g, b["name"] + ".vts"))
        check(dims_of(v) == b["dims"], f"{b['name']}.vts: dims {dims_of(v)}, the summary's {b['dims']}")
        for a in ("jacobian", "skew_deg"):
            check(v.GetCellData().GetArray(a) is not None, f"{b['name']}.vts: no cell array {a}")
        for a in ("stretching_ratio",):
            check(v.GetPointData().GetArray(a) is not None, f"{b['name']}.vts: no point array {a}")
        jac = v.GetCellData().GetArray("jacobian")
        if jac is not None:
            q = json.load(open(os.path.join(g, "quality.json")))["blocks"][n]
            j = vtk_to_numpy(jac)
            check(abs(j.min() - q["min_jacobian"]) <= 1e-12 * abs(q["min_jacobian"]) and abs(j.max() - q["max_jacobian"]) <= 1e-12 * abs(q["max_jacobian"]),
                  f"{b['name']}.vts: jacobian range [{j.min()}, {j.max()}], quality.json [{q['min_jacobian']}, {q['max_jacobian']}]")
        if n < plot3d.GetNumberOfBlocks():
            pb = plot3d.GetBlock(n)
            check(dims_of(pb) == b["dims"], f"grid.xyz block {n}: dims {dims_of(pb)}, the summary's {b['dims']}")
            check(np.array_equal(points(pb), points(v)), f"grid.xyz block {n}: points differ from {b['name']}.vts")
        if b["name"] == "sphere":
            nd = dims_of(v)
            x = points(v).reshape(nd[2], nd[1], nd[0], 3)
            gap = np.abs(x[:, :, 0, :] - x[:, :, -1, :]).max()
            check(gap < 1e-12, f"{b['name']}.vts: seam open, first and last azimuthal planes {gap} apart")


if __name__ == "__main__":
    for kind, d in zip(sys.argv[1::2], sys.argv[2::2]):
        {"run": check_run, "mesh": check_mesh}[kind](d)
    sys.exit(1 if failures else 0)

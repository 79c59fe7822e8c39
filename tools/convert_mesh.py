#!/usr/bin/python3
"""Converts an Abaqus (.inp) or Exodus (.e, .exo) surface mesh to Gmsh MSH 4.1 ASCII for pdshell.

Usage: convert_mesh.py IN OUT.msh [--scale S]

Reads the mesh with meshio (Debian: python3-meshio) and writes the MSH text itself (meshio's
Gmsh writer drops the sets). What the .msh holds:
  - the nodes and elements, with the input's node and element numbers as tags where the input
    has them (Abaqus ids; Exodus node_num_map / elem_num_map), else 1, 2, ...;
  - triangles, quadrangles, tri6, quad8, quad9 (2D) and lines (1D); volume elements are an error;
  - every element set (Abaqus *ELSET or ELSET= on *ELEMENT; Exodus element blocks, named by
    eb_names or "block<id>") of 2D elements as a 2D physical group ("<part>.<set>" in pdshell);
    a set of line elements as a 1D group;
  - every node set (Abaqus *NSET, Exodus node sets) as a 1D physical group (a curve, pdshell's
    edge sets "<part>.<set>" / "<set>") holding those nodes: each node lies on a point entity
    that bounds the curve, so the group has exactly the set's nodes and no line elements. A node
    set named like an element set becomes "<name>_nodes".
Coordinates are multiplied by S (default 1). Exit status 1 with a message on any error.
"""
import argparse
import os
import sys


def fail(msg):
    sys.stderr.write("convert_mesh: error: " + msg + "\n")
    sys.exit(1)


# meshio cell type -> (Gmsh type, dimension, corner count). Node orders agree (corners first).
GMSH_TYPES = {
    "vertex": (15, 0), "line": (1, 1), "line3": (8, 1),
    "triangle": (2, 2), "quad": (3, 2), "triangle6": (9, 2), "quad8": (16, 2), "quad9": (10, 2),
}


def read_abaqus(path):
    """meshio's reader, recording the Abaqus node and element ids it parses (it drops them)."""
    import meshio
    try:
        from meshio.abaqus import _abaqus
        _abaqus._read_nodes, _abaqus._read_cells
    except (ImportError, AttributeError):  # another meshio: its numbers are lost, 1, 2, ... then
        sys.stderr.write("convert_mesh: note: this meshio hides the Abaqus numbers: numbering "
                         "nodes and elements 1, 2, ...\n")
        mesh = meshio.read(path, file_format="abaqus")
        n = [len(b.data) for b in mesh.cells]
        etags = [list(range(sum(n[:k]) + 1, sum(n[:k + 1]) + 1)) for k in range(len(n))]
        sets = {k: [list(map(int, a)) for a in v] for k, v in mesh.cell_sets.items()}
        return (mesh, list(range(1, len(mesh.points) + 1)), etags, sets,
                {k: list(map(int, v)) for k, v in mesh.point_sets.items()})
    node_ids, cell_ids = [], []
    orig_nodes, orig_cells = _abaqus._read_nodes, _abaqus._read_cells

    def nodes(f):
        out = orig_nodes(f)
        node_ids.append(out[1])
        return out

    def cells(f, params, point_ids):
        out = orig_cells(f, params, point_ids)
        cell_ids.append(out[2])
        return out

    with open(path, errors="replace") as f:
        if any(line.lstrip().upper().startswith("*INCLUDE") for line in f):
            fail(path + ": *INCLUDE is not supported: merge the included files into one .inp")
    _abaqus._read_nodes, _abaqus._read_cells = nodes, cells
    try:
        mesh = meshio.read(path, file_format="abaqus")
    finally:
        _abaqus._read_nodes, _abaqus._read_cells = orig_nodes, orig_cells
    if len(node_ids) != 1:
        fail(path + ": %d *NODE blocks (meshio reads one): put all nodes in one *NODE block"
             % len(node_ids))
    ntags = [0] * len(mesh.points)
    for nid, k in node_ids[0].items():
        ntags[k] = int(nid)
    etags = []
    for ids in cell_ids:
        block = [0] * len(ids)
        for eid, k in ids.items():
            block[k] = int(eid)
        etags.append(block)
    sets = {name: [list(map(int, a)) for a in arrays] for name, arrays in mesh.cell_sets.items()}
    nsets = {name: list(map(int, a)) for name, a in mesh.point_sets.items()}
    return mesh, ntags, etags, sets, nsets


def read_exodus(path):
    import meshio
    import netCDF4
    mesh = meshio.read(path, file_format="exodus")
    ntags = list(range(1, len(mesh.points) + 1))
    etags, sets, nsets = [], {}, {}
    with netCDF4.Dataset(path) as nc:
        v = nc.variables
        if "node_num_map" in v:
            ntags = [int(t) for t in v["node_num_map"][:]]
        n_cells = sum(len(b.data) for b in mesh.cells)
        emap = [int(t) for t in v["elem_num_map"][:]] if "elem_num_map" in v else \
            list(range(1, n_cells + 1))

        def names(var, prop, prefix, n):
            ids = [int(i) for i in v[prop][:]] if prop in v else list(range(1, n + 1))
            out = ["%s%d" % (prefix, i) for i in ids]
            if var in v:
                v[var].set_auto_mask(False)
                for k, chars in enumerate(v[var][:]):
                    s = b"".join(chars).decode("utf-8", "replace").strip("\x00 ")
                    if s:
                        out[k] = s
            return out

        blocks = names("eb_names", "eb_prop1", "block", len(mesh.cells))
        at = 0
        for k, b in enumerate(mesh.cells):
            etags.append(emap[at:at + len(b.data)])
            sets[blocks[k]] = [list(range(len(c.data))) if j == k else [] for j, c in
                               enumerate(mesh.cells)]
            at += len(b.data)
        ns_vars = sorted((int(key[7:]), key) for key in v if key.startswith("node_ns") and
                         key[7:].isdigit())
        ns_names = names("ns_names", "ns_prop1", "nodeset", len(ns_vars))
        for (_, key), name in zip(ns_vars, ns_names):
            nsets[name] = [int(i) - 1 for i in v[key][:]]
    return mesh, ntags, etags, sets, nsets


def check_name(name, what):
    if not name or '"' in name or "\n" in name:
        fail("%s name %r cannot be a Gmsh physical name" % (what, name))
    return name


def convert(src, dst, scale):
    ext = os.path.splitext(src)[1].lower()
    if not os.path.isfile(src):
        fail(src + ": no such file")
    if ext not in (".inp", ".e", ".exo"):
        fail(src + ": unknown mesh format '%s' (known: .inp Abaqus, .e/.exo Exodus)" % ext)
    try:
        import meshio  # noqa: F401
    except ImportError:
        fail("meshio is not installed (Debian: apt-get install python3-meshio)")
    try:
        mesh, ntags, etags, sets, nsets = (read_abaqus if ext == ".inp" else read_exodus)(src)
    except SystemExit:
        raise
    except KeyError as e:  # meshio looks nodes and element types up in dicts
        fail("%s: cannot read the mesh: an unknown node number or element type: %s" % (src, e))
    except Exception as e:  # meshio's ReadError, KeyError of an unknown type, netCDF errors
        fail("%s: cannot read the mesh: %s" % (src, e))

    # Elements: (gmsh type, dim, tag, node indices, block index, index in block).
    elements = []
    for k, block in enumerate(mesh.cells):
        if block.type not in GMSH_TYPES:
            fail("%s: %d '%s' elements: not a surface element type (supported: %s)"
                 % (src, len(block.data), block.type, ", ".join(GMSH_TYPES)))
        gtype, dim = GMSH_TYPES[block.type]
        for i, conn in enumerate(block.data):
            elements.append((gtype, dim, etags[k][i], [int(n) for n in conn], k, i))
    if not any(e[1] == 2 for e in elements):
        fail(src + ": no 2D elements (triangles or quadrangles): nothing to make a shell of")
    if len(set(e[2] for e in elements)) != len(elements):
        fail(src + ": duplicate element numbers")
    if len(set(ntags)) != len(ntags) or min(ntags) <= 0:
        fail(src + ": node numbers must be positive and distinct")

    # Physical groups: element sets by the dimension of their elements, then node sets.
    index = {(e[4], e[5]): j for j, e in enumerate(elements)}
    groups = []  # (dim, tag, name, element indices or node indices)
    for name, per_block in sets.items():
        els = sorted(index[(k, i)] for k, ids in enumerate(per_block) for i in ids)
        dims = set(elements[j][1] for j in els)
        if not els:
            continue
        if len(dims) > 1:  # a set of shells and lines: its 2D elements
            els = [j for j in els if elements[j][1] == 2]
            dims = {2}
        dim = dims.pop()
        if dim == 0:
            nsets.setdefault(name, sorted(set(n for j in els for n in elements[j][3])))
            continue
        groups.append((dim, len(groups) + 1, check_name(name, "element set"), els))
    taken = set(g[2] for g in groups)
    for name, nodes in nsets.items():
        nodes = sorted(set(nodes))
        if not nodes:
            continue
        name = check_name(name + "_nodes" if name in taken else name, "node set")
        taken.add(name)
        groups.append((0, len(groups) + 1, name, nodes))  # 0: a node set (written as a curve)

    # Entities: one surface or curve per distinct group membership of its elements; one point per
    # node of a node set, bounding one curve per node set.
    member = [[] for _ in elements]
    for dim, tag, name, items in groups:
        if dim > 0:
            for j in items:
                member[j].append(tag)
    entities = {1: {}, 2: {}}  # entities[dim][membership] = (tag, elements)
    for j, e in enumerate(elements):
        if e[1] == 0:
            continue
        ents = entities[e[1]]
        key = tuple(member[j])
        if key not in ents:
            ents[key] = (len(ents) + 1, [])
        ents[key][1].append(j)
    set_nodes = sorted(set(n for g in groups if g[0] == 0 for n in g[3]))
    point_tag = {n: k + 1 for k, n in enumerate(set_nodes)}
    n_curves = len(entities[1])
    node_curves = [(n_curves + k + 1, g) for k, g in enumerate(g for g in groups if g[0] == 0)]

    x = [[float(c) * scale for c in p] + [0.0] * (3 - len(p)) for p in mesh.points]
    out = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat", "$PhysicalNames", str(len(groups))]
    out += ['%d %d "%s"' % (1 if d == 0 else d, t, n) for d, t, n, _ in groups]
    out += ["$EndPhysicalNames", "$Entities"]
    out.append("%d %d %d 0" % (len(set_nodes), n_curves + len(node_curves), len(entities[2])))

    def box(nodes):
        lo = [min(x[n][c] for n in nodes) for c in range(3)]
        hi = [max(x[n][c] for n in nodes) for c in range(3)]
        return " ".join(repr(v) for v in lo + hi)

    for n in set_nodes:
        out.append("%d %s 0" % (point_tag[n], " ".join(repr(v) for v in x[n])))
    for key, (tag, els) in entities[1].items():
        out.append("%d %s %d %s 0" % (tag, box([n for j in els for n in elements[j][3]]),
                                      len(key), " ".join(map(str, key))))
    for tag, (_, ptag, _, nodes) in node_curves:
        out.append("%d %s 1 %d %d %s" % (tag, box(nodes), ptag, len(nodes),
                                         " ".join(str(point_tag[n]) for n in nodes)))
    for key, (tag, els) in entities[2].items():
        out.append("%d %s %d %s 0" % (tag, box([n for j in els for n in elements[j][3]]),
                                      len(key), " ".join(map(str, key))))
    out.append("$EndEntities")

    # Nodes: those of node sets on their points, the others on the first surface.
    rest = [n for n in range(len(x)) if n not in point_tag]
    blocks = [(0, point_tag[n], [n]) for n in set_nodes] + ([(2, 1, rest)] if rest else [])
    out += ["$Nodes", "%d %d %d %d" % (len(blocks), len(x), min(ntags), max(ntags))]
    for dim, tag, nodes in blocks:
        out.append("%d %d 0 %d" % (dim, tag, len(nodes)))
        out += [str(ntags[n]) for n in nodes]
        out += ["%r %r %r" % tuple(x[n]) for n in nodes]
    out.append("$EndNodes")

    # Elements, one block per (entity, type); point elements are dropped (node sets carry them).
    eblocks = []
    for dim in (1, 2):
        for tag, els in entities[dim].values():
            by_type = {}
            for j in els:
                by_type.setdefault(elements[j][0], []).append(j)
            eblocks += [(dim, tag, t, js) for t, js in by_type.items()]
    kept = [j for b in eblocks for j in b[3]]
    tags = [elements[j][2] for j in kept]
    out += ["$Elements", "%d %d %d %d" % (len(eblocks), len(kept), min(tags), max(tags))]
    for dim, tag, t, js in eblocks:
        out.append("%d %d %d %d" % (dim, tag, t, len(js)))
        out += ["%d %s" % (elements[j][2], " ".join(str(ntags[n]) for n in elements[j][3]))
                for j in js]
    out.append("$EndElements")
    try:
        with open(dst, "w") as f:
            f.write("\n".join(out) + "\n")
    except OSError as e:
        fail("%s: cannot write: %s" % (dst, e.strerror))
    n2 = sum(1 for e in elements if e[1] == 2)
    summary = ", ".join("%s (%s)" % (n, "nodes" if d == 0 else "%dD" % d) for d, _, n, _ in groups)
    print("convert_mesh: %s: %d nodes, %d surface elements; groups: %s"
          % (dst, len(x), n2, summary or "none"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("input", help="Abaqus .inp or Exodus .e/.exo mesh")
    ap.add_argument("output", help="the MSH 4.1 ASCII file to write")
    ap.add_argument("--scale", type=float, default=1.0, help="coordinate factor (e.g. 1e-3: mm)")
    a = ap.parse_args()
    if not (a.scale > 0.0) or a.scale == float("inf"):
        fail("--scale must be a positive number")
    convert(a.input, a.output, a.scale)


if __name__ == "__main__":
    main()

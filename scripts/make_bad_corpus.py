#!/usr/bin/env python3
"""Generates tests/data/bad/: small malformed scene files, one problem each, and
tests/data/bad/EXPECTED.tsv (file name, TAB, words the one-line error must contain, '|'
separated). tests/test_bad_corpus.cpp runs `ofs info` on every file listed there and checks
exit 2, one stderr line naming the file and those words, under 1 s and 200 MB (STEP, IGES and
BREP files too: OpenCASCADE reads them in a child process).

Usage: python3 scripts/make_bad_corpus.py [OUT_DIR]   (default: tests/data/bad next to this
script). Deterministic: the same bytes every run. Files named fuzz-*.* in OUT_DIR (crashes and
hangs found by scripts/fuzz.sh, then fixed) are kept; list them in FUZZ_FOUND below with their
expected words so they stay in EXPECTED.tsv.
"""
import base64
import copy
import json
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "tests", "data", "bad")

# Cases the fuzzer found (files fuzz-*.glb/.gltf/... kept in OUT): name -> expected words.
FUZZ_FOUND = {
    # binary OFF whose edge count (0x46000000) overflowed CGAL's int 2 * edges (UBSan)
    "fuzz-crash-527397528880.off": ["bad edge count 1174405120"],
}

expected = {}  # file name -> list of words


def put(name, data, *words):
    if isinstance(data, str):
        data = data.encode("utf-8")
    assert name not in expected, name
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)
    expected[name] = list(words)


def f32(*v):
    return struct.pack("<%df" % len(v), *v)


def u16(*v):
    return struct.pack("<%dH" % len(v), *v)


def u32(*v):
    return struct.pack("<%dI" % len(v), *v)


TRI_POS = f32(0, 0, 0, 1, 0, 0, 0, 1, 0)  # 36 bytes
TRI_IDX = u16(0, 1, 2) + b"\0\0"          # 6 bytes + 2 padding


def tri():
    """A valid one-triangle document (positions then uint16 indices in buffer 0) and its bytes."""
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"name": "tri", "mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "mode": 4}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"},
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6},
        ],
    }
    return doc, TRI_POS + TRI_IDX


def data_uri(b):
    return "data:application/octet-stream;base64," + base64.b64encode(b).decode()


def gltf(name, doc, bin_, *words, byte_length=None):
    """NAME.gltf with `bin_` as buffer 0's data URI (unless the doc already has buffers)."""
    d = copy.deepcopy(doc)
    if "buffers" not in d and bin_ is not None:
        d["buffers"] = [{"byteLength": len(bin_) if byte_length is None else byte_length, "uri": data_uri(bin_)}]
    put(name, json.dumps(d, separators=(",", ":")), *words)


def glb_bytes(doc_or_text, bin_, version=2, json_type=0x4E4F534A, length=None):
    j = doc_or_text if isinstance(doc_or_text, bytes) else json.dumps(doc_or_text, separators=(",", ":")).encode()
    j += b" " * (-len(j) % 4)
    body = u32(len(j), json_type) + j
    if bin_ is not None:
        b = bin_ + b"\0" * (-len(bin_) % 4)
        body += u32(len(b), 0x004E4942) + b
    total = 12 + len(body)
    return b"glTF" + u32(version, total if length is None else length) + body


def glb_doc(doc, bin_len):
    d = copy.deepcopy(doc)
    d["buffers"] = [{"byteLength": bin_len}]
    return d


# ---- CAD (STEP, IGES, BREP) ----

def step_box(sx=10.0, sy=20.0, sz=30.0, name="box", scale=1.0):
    """A valid AP214 STEP file (text): one MANIFOLD_SOLID_BREP box [0,sx]x[0,sy]x[0,sz] mm (x scale),
    followed by the entity list, so that variants can break one thing each."""
    ents = []

    def add(text):
        ents.append(text)
        return "#%d" % len(ents)
    ac = add("APPLICATION_CONTEXT('automotive design')")
    add("APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,%s)" % ac)
    pc = add("PRODUCT_CONTEXT('',%s,'mechanical')" % ac)
    pr = add("PRODUCT('%s','%s','',(%s))" % (name, name, pc))
    pdf = add("PRODUCT_DEFINITION_FORMATION('','',%s)" % pr)
    pdc = add("PRODUCT_DEFINITION_CONTEXT('part definition',%s,'design')" % ac)
    pd = add("PRODUCT_DEFINITION('design','',%s,%s)" % (pdf, pdc))
    pds = add("PRODUCT_DEFINITION_SHAPE('','',%s)" % pd)
    sdr = len(ents)
    add(None)
    mm = add("( LENGTH_UNIT() NAMED_UNIT(*) SI_UNIT(.MILLI.,.METRE.) )")
    rad = add("( NAMED_UNIT(*) PLANE_ANGLE_UNIT() SI_UNIT($,.RADIAN.) )")
    sr = add("( NAMED_UNIT(*) SI_UNIT($,.STERADIAN.) SOLID_ANGLE_UNIT() )")
    unc = add("UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-07),%s,'distance_accuracy_value','confusion accuracy')" % mm)
    ctx = add("( GEOMETRIC_REPRESENTATION_CONTEXT(3) GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((%s)) "
              "GLOBAL_UNIT_ASSIGNED_CONTEXT((%s,%s,%s)) REPRESENTATION_CONTEXT('',''))" % (unc, mm, rad, sr))

    def pt(p):
        return add("CARTESIAN_POINT('',(%s))" % ",".join("%.1f" % (c * scale) if abs(c * scale) < 1e6 else "%.1E" % (c * scale) for c in p))

    def dr(d):
        return add("DIRECTION('',(%s))" % ",".join("%.1f" % c for c in d))
    corners = {(i, j, k): (i * sx, j * sy, k * sz) for i in (0, 1) for j in (0, 1) for k in (0, 1)}
    vtx = {key: add("VERTEX_POINT('',%s)" % pt(p)) for key, p in sorted(corners.items())}
    edges = {}

    def edge(a, b):
        if (b, a) in edges:
            return edges[(b, a)], ".F."
        pa, pb = corners[a], corners[b]
        d = [pb[m] - pa[m] for m in range(3)]
        length = max(abs(c) for c in d)
        v = add("VECTOR('',%s,%s)" % (dr([c / length for c in d]), "%.1f" % (length * scale) if length * scale < 1e6 else "%.1E" % (length * scale)))
        line = add("LINE('',%s,%s)" % (pt(pa), v))
        edges[(a, b)] = add("EDGE_CURVE('',%s,%s,%s,.T.)" % (vtx[a], vtx[b], line))
        return edges[(a, b)], ".T."
    quads = [((0, 0, -1), [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)]),
             ((0, 0, 1), [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]),
             ((0, -1, 0), [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)]),
             ((0, 1, 0), [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)]),
             ((-1, 0, 0), [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)]),
             ((1, 0, 0), [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)])]
    faces = []
    for n, q in quads:
        oes = []
        for m in range(4):
            e, sense = edge(q[m], q[(m + 1) % 4])
            oes.append(add("ORIENTED_EDGE('',*,*,%s,%s)" % (e, sense)))
        bound = add("FACE_OUTER_BOUND('',%s,.T.)" % add("EDGE_LOOP('',(%s))" % ",".join(oes)))
        ref = (1, 0, 0) if n[0] == 0 else (0, 1, 0)
        plane = add("PLANE('',%s)" % add("AXIS2_PLACEMENT_3D('',%s,%s,%s)" % (pt(corners[q[0]]), dr(n), dr(ref))))
        faces.append(add("ADVANCED_FACE('',(%s),%s,.T.)" % (bound, plane)))
    solid = add("MANIFOLD_SOLID_BREP('%s',%s)" % (name, add("CLOSED_SHELL('',(%s))" % ",".join(faces))))
    origin = add("AXIS2_PLACEMENT_3D('',%s,%s,%s)" % (pt((0, 0, 0)), dr((0, 0, 1)), dr((1, 0, 0))))
    rep = add("ADVANCED_BREP_SHAPE_REPRESENTATION('',(%s,%s),%s)" % (origin, solid, ctx))
    ents[sdr] = "SHAPE_DEFINITION_REPRESENTATION(%s,%s)" % (pds, rep)
    return ents


STEP_HEAD = ("ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('ofs bad corpus'),'2;1');\n"
             "FILE_NAME('corpus.step','2024-01-01T00:00:00',(''),(''),'','','');\n"
             "FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n")
STEP_TAIL = "ENDSEC;\nEND-ISO-10303-21;\n"


def step_text(ents, extra=()):
    body = "".join("#%d = %s;\n" % (i + 1, e) for i, e in enumerate(ents))
    body += "".join("%s;\n" % e for e in extra)
    return STEP_HEAD + body + STEP_TAIL


def find_entity(ents, prefix, nth=0):
    hits = [i for i, e in enumerate(ents) if e.startswith(prefix)]
    return hits[nth]


def iges_text(entities, drop_terminate=False, d_edit=None, global_params=None):
    """An IGES file (fixed 80 columns): `entities` is a list of (type, "params;") in order;
    d_edit(lines) may change the directory records (a list of 72-column strings) in place."""
    def rec(data, letter, n):
        return "%-72s%s%7d\n" % (data, letter, n)
    g = global_params or ("1H,,1H;,6Hcorpus,10Hcorpus.igs,3Hofs,3Hofs,32,38,6,308,15,6Hcorpus,1.,2,2HMM,1,0.01,"
                          "15H20240101.000000,1E-07,100.,3Hofs,,11,0,15H20240101.000000;")
    s_lines = [rec("ofs bad corpus", "S", 1)]
    g_lines = [rec(g[i:i + 72], "G", k + 1) for k, i in enumerate(range(0, len(g), 72))]
    d, pl = [], []
    for k, (etype, params) in enumerate(entities):
        de = 2 * k + 1
        chunks = [params[i:i + 64] for i in range(0, len(params), 64)] or [""]
        first = len(pl) + 1
        for c in chunks:
            pl.append("%-64s%8d" % (c, de))
        d.append("%8d%8d%8d%8d%8d%8d%8d%8d%8s" % (etype, first, 0, 0, 0, 0, 0, 0, "00000000"))
        d.append("%8d%8d%8d%8d%8d%8s%8s%8s%8d" % (etype, 0, 0, len(chunks), 0, "", "", "", 0))
    if d_edit:
        d_edit(d)
    d_lines = [rec(x, "D", k + 1) for k, x in enumerate(d)]
    p_lines = [rec(x, "P", k + 1) for k, x in enumerate(pl)]
    t = "S%7dG%7dD%7dP%7d" % (len(s_lines), len(g_lines), len(d_lines), len(p_lines))
    out = "".join(s_lines + g_lines + d_lines + p_lines)
    if not drop_terminate:
        out += rec(t, "T", 1)
    return out


BREP_HEAD = ("DBRep_DrawableShape\n\nCASCADE Topology V3, (c) Open Cascade\nLocations 0\nCurve2ds 0\nCurves 0\n"
             "Polygon3D 0\nPolygonOnTriangulations 0\nSurfaces 0\nTriangulations 0\n\n")
BREP_VERTEX = BREP_HEAD + "TShapes 1\nVe\n1e-07\n1 2 3\n0 0\n\n1101101\n*\n\n+1 0 \n"
BREP_EMPTY_COMPOUND = BREP_HEAD + "TShapes 1\nCo\n\n1100000\n*\n\n+1 0 \n"


def main():
    os.makedirs(OUT, exist_ok=True)
    for f in os.listdir(OUT):
        if not f.startswith("fuzz-"):
            os.remove(os.path.join(OUT, f))
    doc, b = tri()
    good_glb = glb_bytes(glb_doc(doc, len(b)), b)

    # ---- empty files, every extension ----
    for ext in ("glb", "gltf", "stl", "obj", "off", "ply"):
        put("empty." + ext, b"", "empty")

    # ---- GLB container: header, magic, version, length, chunks ----
    put("glb-magic-only.glb", b"glTF", "truncated")
    put("glb-header-10-bytes.glb", good_glb[:10], "truncated")
    put("glb-header-only.glb", b"glTF" + u32(2, 12), "truncated", "header needs 20")
    put("glb-version-1.glb", glb_bytes(glb_doc(doc, len(b)), b, version=1), "version 1", "need 2")
    put("glb-version-3.glb", glb_bytes(glb_doc(doc, len(b)), b, version=3), "version 3", "need 2")
    put("glb-length-too-big.glb", glb_bytes(glb_doc(doc, len(b)), b, length=len(good_glb) + 100), "truncated")
    put("glb-length-too-small.glb", glb_bytes(glb_doc(doc, len(b)), b, length=len(good_glb) - 8), "bytes after")
    put("glb-length-2g.glb", glb_bytes(glb_doc(doc, len(b)), b, length=0x80000000), "truncated")
    forged = bytearray(good_glb)
    forged[12:16] = u32(0x7FFFFFFF)
    put("glb-json-chunk-length-forged.glb", bytes(forged), "truncated", "chunk")
    jlen = struct.unpack("<I", good_glb[12:16])[0]
    forged = bytearray(good_glb)
    forged[20 + jlen:24 + jlen] = u32(0xFFFFFFF0)
    put("glb-bin-chunk-length-forged.glb", bytes(forged), "truncated", "chunk")
    cut = good_glb[: 20 + jlen + 4]
    put("glb-bin-chunk-header-cut.glb", b"glTF" + u32(2, len(cut)) + cut[12:], "truncated", "incomplete chunk header")
    put("glb-truncated-in-json.glb", good_glb[: 20 + jlen // 2], "truncated")
    put("glb-truncated-in-bin.glb", good_glb[:-10], "truncated")
    put("glb-first-chunk-bin.glb", glb_bytes(glb_doc(doc, len(b)), b, json_type=0x004E4942),
        "does not start with a JSON chunk")
    put("glb-no-bin-chunk.glb", glb_bytes(glb_doc(doc, len(b)), None), "BIN chunk")
    put("glb-bin-shorter-than-bytelength.glb", glb_bytes(glb_doc(doc, 400), b), "byteLength 400", "BIN chunk")
    put("glb-json-garbage.glb", glb_bytes(b"{\"asset\": {\"version\": \"2.0\"", b), "invalid JSON")
    put("glb-json-binary-bytes.glb", glb_bytes(bytes(range(256)), b), "invalid JSON")
    put("glb-wrong-magic.glb", b"gLTF" + good_glb[4:], "not a glTF file", "invalid JSON")

    # ---- JSON syntax and required members ----
    put("json-trailing-comma.gltf", '{"asset": {"version": "2.0"},}', "invalid JSON")
    put("json-unclosed.gltf", '{"asset": {"version": "2.0"}, "nodes": [', "invalid JSON")
    put("json-array-top.gltf", '[1, 2, 3]', "not a glTF file", "asset")
    put("json-nul-bytes.gltf", b'{"asset": {"version": "2.0"}\0\0\0}', "invalid JSON")
    put("json-bad-utf8.gltf", b'{"asset": {"version": "2.0", "generator": "\xff\xfe"}}', "invalid JSON")
    put("json-number-overflow.gltf", '{"asset": {"version": "2.0"}, "scene": 1e400}', "invalid JSON")
    put("json-missing-asset.gltf", json.dumps({k: v for k, v in doc.items() if k != "asset"}), "asset")
    d = copy.deepcopy(doc); del d["asset"]["version"]
    gltf("json-missing-version.gltf", d, b, "version")
    d = copy.deepcopy(doc); d["asset"]["version"] = "1.0"
    gltf("json-version-1.gltf", d, b, "version 1.0", "not supported")
    d = copy.deepcopy(doc); d["asset"] = "2.0"
    gltf("json-asset-not-object.gltf", d, b, "asset")
    d = copy.deepcopy(doc); del d["accessors"]
    gltf("missing-accessors.gltf", d, b, "accessor", "out of bounds")
    d = copy.deepcopy(doc); del d["bufferViews"]
    gltf("missing-bufferviews.gltf", d, b, "bufferView")
    d = copy.deepcopy(doc)
    put("missing-buffers.gltf", json.dumps(d), "buffer")
    d = copy.deepcopy(doc); del d["meshes"][0]["primitives"][0]["attributes"]["POSITION"]
    gltf("missing-position.gltf", d, b, "no POSITION")
    d = copy.deepcopy(doc); d["buffers"] = [{"uri": data_uri(b)}]
    gltf("missing-bytelength.gltf", d, b, "buffer 0", "byteLength")
    d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": len(b)}]
    gltf("gltf-buffer-without-uri.gltf", d, b, "buffer 0", "no uri")
    d = copy.deepcopy(doc); d["nodes"][0]["mesh"] = 5
    gltf("node-mesh-out-of-range.gltf", d, b, "mesh 5")
    d = copy.deepcopy(doc); d["scene"] = 3
    gltf("scene-out-of-range.gltf", d, b, "scene 3")
    d = copy.deepcopy(doc); d["scenes"] = [{"nodes": [4]}]
    gltf("scene-node-out-of-range.gltf", d, b, "node 4")
    d = copy.deepcopy(doc); d["nodes"][0]["children"] = [9]
    gltf("node-child-out-of-range.gltf", d, b, "node 0", "child")
    d = copy.deepcopy(doc); d["nodes"][0]["children"] = [0]
    gltf("node-cycle.gltf", d, b, "node 0")
    d = copy.deepcopy(doc); d["nodes"] = [{"mesh": 0, "children": [2]}, {"mesh": 0, "children": [2]}, {"mesh": 0}]
    d["scenes"] = [{"nodes": [0, 1]}]
    gltf("node-two-parents.gltf", d, b, "node 2", "reached twice")
    d = copy.deepcopy(doc); d["nodes"][0]["matrix"] = [1] * 15
    gltf("node-matrix-15-numbers.gltf", d, b, "node 0", "matrix")
    d = copy.deepcopy(doc); d["nodes"][0]["matrix"] = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]
    d["nodes"][0]["translation"] = [1, 2, 3]
    gltf("node-matrix-and-trs.gltf", d, b, "node 0", "both a matrix")
    d = copy.deepcopy(doc); d["nodes"][0]["rotation"] = [0, 0, "x", 1]
    gltf("node-rotation-string.gltf", d, b, "node 0", "rotation")
    d = copy.deepcopy(doc); d["scenes"] = [{"nodes": []}]
    gltf("empty-scene.gltf", d, b, "empty scene")
    d = copy.deepcopy(doc); del d["scenes"]; del d["scene"]
    gltf("no-scenes.gltf", d, b, "empty scene")
    d = copy.deepcopy(doc); d["buffers"] = {"byteLength": 44}
    gltf("buffers-not-array.gltf", d, b, "buffers", "not an array")

    # ---- buffers shorter than byteLength, zero, data URIs ----
    gltf("buffer-data-uri-short.gltf", doc, b, "buffer 0", "shorter than its byteLength", byte_length=len(b) + 40)
    d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": 0, "uri": "data:application/octet-stream;base64,"}]
    gltf("buffer-bytelength-zero.gltf", d, b, "buffer 0", "byteLength 0")
    d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": len(b), "uri": "data:application/octet-stream,hello"}]
    gltf("data-uri-not-base64.gltf", d, b, "buffer 0", "not base64")
    d = copy.deepcopy(doc)
    d["buffers"] = [{"byteLength": 12, "uri": "data:application/octet-stream;base64,!!!!****@@@@~~~~"}]
    gltf("data-uri-bad-base64-chars.gltf", d, b, "Failed to decode", "base64")
    d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": len(b), "uri": "corpus-short.bin"}]
    put("corpus-short.bin", b[:20])
    gltf("buffer-file-short.gltf", d, b, "buffer 0", "shorter than its byteLength")
    d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": len(b), "uri": "no-such-file.bin"}]
    gltf("buffer-file-missing.gltf", d, b, "buffer 0", "not found")

    # ---- URIs that leave the folder ----
    for name, uri in [("uri-dotdot-passwd", "../../etc/passwd"), ("uri-absolute", "/etc/passwd"),
                      ("uri-file-scheme", "file:///etc/passwd"), ("uri-percent-dotdot", "%2e%2e/%2e%2e/etc/passwd"),
                      ("uri-backslash-dotdot", "..\\..\\etc\\passwd"), ("uri-http", "http://example.com/a.bin"),
                      ("uri-inner-dotdot", "sub/../../etc/passwd")]:
        d = copy.deepcopy(doc); d["buffers"] = [{"byteLength": 42, "uri": uri}]
        gltf(name + ".gltf", d, b, "buffer 0", "folder", "refused")
    d = copy.deepcopy(doc); d["images"] = [{"uri": "../../etc/passwd"}]
    gltf("image-uri-dotdot.gltf", d, b, "image 0", "folder", "refused")

    # ---- bufferViews and accessors out of range ----
    d = copy.deepcopy(doc); d["bufferViews"][1]["byteLength"] = 600
    gltf("bufferview-past-buffer.gltf", d, b, "bufferView 1", "outside buffer 0")
    d = copy.deepcopy(doc); d["bufferViews"][0]["byteOffset"] = 4294967290
    gltf("bufferview-offset-huge.gltf", d, b, "bufferView 0", "outside buffer 0")
    d = copy.deepcopy(doc); d["bufferViews"][0]["buffer"] = 3
    gltf("bufferview-buffer-index.gltf", d, b, "buffer 3")
    d = copy.deepcopy(doc); d["accessors"][0]["count"] = 4
    gltf("accessor-count-past-view.gltf", d, b, "accessor 0", "bufferView 0")
    d = copy.deepcopy(doc); d["accessors"][1]["byteOffset"] = 2
    gltf("accessor-offset-past-view.gltf", d, b, "accessor 1", "bufferView 1")
    d = copy.deepcopy(doc); d["accessors"][0]["bufferView"] = 7
    gltf("accessor-bufferview-index.gltf", d, b, "bufferView 7")
    d = copy.deepcopy(doc); del d["accessors"][0]["bufferView"]
    gltf("accessor-no-bufferview.gltf", d, b, "accessor 0", "no bufferView")
    d = copy.deepcopy(doc); d["bufferViews"][0]["byteStride"] = 4
    gltf("stride-overlapping.gltf", d, b, "byteStride", "smaller")
    d = copy.deepcopy(doc); d["bufferViews"][0]["byteStride"] = 252
    gltf("stride-past-view.gltf", d, b, "accessor 0", "bufferView 0")
    d = copy.deepcopy(doc); d["accessors"][0]["count"] = 2 ** 31
    gltf("huge-count-2e31-position.gltf", d, b, "accessor 0")
    d = copy.deepcopy(doc); d["accessors"][1]["count"] = 2 ** 31 - 1
    gltf("huge-count-2e31-indices.gltf", d, b, "more than 50000000 triangles")
    d = copy.deepcopy(doc); d["accessors"][1]["count"] = 2 ** 32 + 3
    gltf("huge-count-2e32.gltf", d, b, "more than 50000000 triangles")
    d = copy.deepcopy(doc); d["accessors"][1]["count"] = 2 ** 31 - 1
    d["nodes"] = [{"mesh": 0} for _ in range(64)]; d["scenes"] = [{"nodes": list(range(64))}]
    gltf("huge-count-instanced.gltf", d, b, "more than 50000000 triangles")
    d = copy.deepcopy(doc); d["accessors"][0]["componentType"] = 9999
    gltf("accessor-bad-componenttype.gltf", d, b, "componentType", "9999")
    d = copy.deepcopy(doc); d["accessors"][0]["type"] = "VEC5"
    gltf("accessor-bad-type.gltf", d, b, "type", "VEC5")
    d = copy.deepcopy(doc); d["accessors"][0]["componentType"] = 5123
    gltf("position-not-float.gltf", d, b, "POSITION", "float VEC3")
    d = copy.deepcopy(doc); d["accessors"][1]["componentType"] = 5126
    gltf("indices-float.gltf", d, b, "accessor 1", "indices")
    d = copy.deepcopy(doc); d["accessors"][1]["type"] = "VEC2"; d["accessors"][1]["count"] = 1
    gltf("indices-not-scalar.gltf", d, b, "indices", "not SCALAR")
    d = copy.deepcopy(doc); d["accessors"][1]["count"] = 2
    gltf("triangles-not-multiple-of-3.gltf", d, b, "not a multiple of 3")
    d = copy.deepcopy(doc)
    d["accessors"][0]["sparse"] = {"count": 1, "indices": {"bufferView": 1, "componentType": 5123},
                                   "values": {"bufferView": 0}}
    gltf("sparse-accessor.gltf", d, b, "sparse")

    # ---- index values >= vertex count ----
    gltf("index-out-of-range-u16.gltf", doc, TRI_POS + u16(0, 1, 3) + b"\0\0", "index 2", "3 vertices")
    d = copy.deepcopy(doc); d["accessors"][1]["componentType"] = 5125; d["bufferViews"][1]["byteLength"] = 12
    gltf("index-out-of-range-u32-max.gltf", d, TRI_POS + u32(0, 0xFFFFFFFF, 1), "4294967295", "3 vertices")
    d = copy.deepcopy(doc); d["accessors"][1]["componentType"] = 5121; d["bufferViews"][1]["byteLength"] = 3
    gltf("index-out-of-range-u8.gltf", d, TRI_POS + bytes([0, 200, 1, 0, 0, 0, 0, 0]), "200", "3 vertices")

    # ---- NaN / Inf positions ----
    nan, inf = float("nan"), float("inf")
    gltf("position-nan.gltf", doc, f32(0, 0, 0, 1, nan, 0, 0, 1, 0) + TRI_IDX, "POSITION 1", "not finite")
    gltf("position-inf.gltf", doc, f32(inf, 0, 0, 1, 0, 0, 0, 1, 0) + TRI_IDX, "POSITION 0", "not finite")
    gltf("position-neg-inf.gltf", doc, f32(0, 0, 0, 1, 0, 0, 0, 1, -inf) + TRI_IDX, "POSITION 2", "not finite")
    glb_nan = glb_bytes(glb_doc(doc, len(b)), f32(nan, nan, nan, 1, 0, 0, 0, 1, 0) + TRI_IDX)
    put("position-nan.glb", glb_nan, "POSITION 0", "not finite")

    # ---- primitive modes ----
    for mode, name in [(0, "points"), (1, "lines"), (3, "line-strip")]:
        d = copy.deepcopy(doc); d["meshes"][0]["primitives"][0]["mode"] = mode
        gltf("mode-%s-only.gltf" % name, d, b, "no triangles", "points or lines")
    d = copy.deepcopy(doc); d["meshes"][0]["primitives"][0]["mode"] = 7
    gltf("mode-invalid-7.gltf", d, b, "mode")

    # ---- extensions ----
    d = copy.deepcopy(doc); d["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    gltf("ext-draco-required.gltf", d, b, "KHR_draco_mesh_compression", "not supported")
    d = copy.deepcopy(doc); d["extensionsRequired"] = ["ACME_teleport"]
    gltf("ext-unknown-required.gltf", d, b, "ACME_teleport", "unknown extension")
    d = copy.deepcopy(doc); d["extensionsRequired"] = "KHR_mesh_quantization"
    gltf("ext-required-not-array.gltf", d, b, "extensionsRequired", "not an array")

    # ---- deep nesting (recursive parsers) ----
    deep = '{"asset":{"version":"2.0"},"extras":' + "[" * 5000 + "]" * 5000 + "}"
    put("json-deeply-nested.gltf", deep, "no scenes")

    # ---- STL ----
    stl = bytearray(84); stl[80:84] = u32(1000)
    put("stl-binary-count-short.stl", bytes(stl) + bytes(50), "binary STL", "1000 triangles")
    stl = bytearray(84); stl[80:84] = u32(0xFFFFFFFF)
    put("stl-binary-count-huge.stl", bytes(stl) + bytes(50), "binary STL", "4294967295 triangles")
    put("stl-ascii-truncated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0",
        "no faces")
    put("stl-ascii-nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\n"
        "vertex 0 1 0\nendloop\nendfacet\nendsolid x\n", "cannot parse")
    put("stl-binary-nan.stl", bytes(80) + u32(1) + f32(0, 0, 1, nan, 0, 0, 1, 0, 0, 0, 1, 0) + b"\0\0",
        "vertex", "non-finite")
    put("stl-ascii-garbage.stl", "solid x\nthis is not an STL file at all\n", "no faces")
    # ---- OBJ ----
    put("obj-index-out-of-range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "line 4", "face index 9", "3 vertices")
    put("obj-index-negative-past.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n", "line 4", "-9", "before the first vertex")
    put("obj-index-zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4", "index 0")
    put("obj-face-two-vertices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "line 4", "2 vertices")
    put("obj-no-faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces")
    put("obj-vertex-nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1", "not finite")
    put("obj-vertex-garbage.obj", "v x y z\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "line 1", "not a number")
    put("obj-index-huge.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n", "line 4", "out of range")
    # ---- OFF ----
    put("off-huge-counts.off", "OFF\n999999999 1 0\n0 0 0\n", "vertex count", "more than the file")
    put("off-huge-face-count.off", "OFF\n3 999999999 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "face count",
        "more than the file")
    put("off-negative-count.off", "OFF\n-3 1 0\n0 0 0\n", "bad vertex count")
    put("off-no-header.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "no OFF header")
    put("off-truncated.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", "vertex 2", "truncated")
    put("off-face-index-out-of-range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "face 0",
        "uses vertex 7", "3 vertices")
    put("off-face-size-huge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n999999999 0 1 2\n", "face 0",
        "vertex count 999999999")
    put("off-face-size-negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n", "face 0", "vertex count -1")
    put("off-face-index-negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "face 0", "uses vertex -1")
    put("off-face-index-huge.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1e300 2\n", "face 0", "uses vertex 1e+300")
    put("off-header-incomplete.off", "OFF\n3\n", "incomplete")
    boff = b"OFF BINARY\n" + struct.pack(">3i", 3, 1, 0) + struct.pack(">9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    put("off-binary-face-size-huge.off", boff + struct.pack(">5i", 2000000000, 0, 1, 2, 0), "face 0",
        "more than the file can hold")
    put("off-binary-negative-vertex-count.off", b"OFF BINARY\n" + struct.pack(">3i", -5, 1, 0), "bad vertex count")
    put("off-binary-index-out-of-range.off", boff + struct.pack(">5i", 3, 0, 1, 3, 0), "face 0", "uses vertex 3")
    put("off-binary-truncated.off", boff[:-8], "truncated")
    put("off-binary-colour-variant.off", b"COFF BINARY\n" + boff[11:], "not supported")
    put("off-edge-count-huge.off", "OFF\n3 1 2000000000\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "bad edge count")
    put("off-n-dimensional.off", "nOFF\n3\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "n-dimensional")
    # ---- PLY ----
    ply_head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n" \
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    put("ply-property-before-element.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
        "property before any element")
    put("ply-huge-element-count.ply", ply_head.replace("vertex 3", "vertex 4000000000") + "0 0 0\n",
        "element count", "more than the file")
    put("ply-no-end-header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header")
    put("ply-bad-format.ply", "ply\nformat text 1.0\nend_header\n", "format")
    put("ply-face-index-out-of-range.ply", ply_head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", "face 0", "vertex 9")
    put("ply-truncated-vertices.ply", ply_head + "0 0 0\n1 0\n", "cannot parse")
    put("ply-binary-truncated.ply", ply_head.replace("ascii", "binary_little_endian") + "\0\0\0\0", "cannot parse")
    put("ply-negative-count.ply", ply_head.replace("vertex 3", "vertex -3"), "bad element count")

    # ---- CAD: STEP, IGES, BREP (read by OpenCASCADE in a child process) ----
    for ext in ("step", "stp", "iges", "igs", "brep"):
        put("empty." + ext, b"", "empty")
    box = step_box()
    good_step = step_text(box)
    put("step-truncated.step", good_step[: len(good_step) * 3 // 5], "truncated", "END-ISO-10303-21")
    put("step-truncated-mid-entity.step", good_step[: len(good_step) // 2] + "\n" + STEP_TAIL, "Incorrect syntax")
    put("step-not-step.step", bytes(range(256)) * 4, "not a STEP file")
    put("step-header-only.step", STEP_HEAD + STEP_TAIL, "no entities")
    e = list(box); i = find_entity(e, "CARTESIAN_POINT")
    e[i] = "CARTESIAN_POINT('',(@@@,\x01\x02,#))"
    put("step-garbage-entity.step", step_text(e), "Incorrect syntax")
    e = list(box); i = find_entity(e, "CARTESIAN_POINT")
    e[i] = "CARTESIAN_POINT('',('one','two','three'))"
    put("step-entity-wrong-types.step", step_text(e), "#%d" % (i + 1))
    e = list(box); i = find_entity(e, "ADVANCED_BREP_SHAPE_REPRESENTATION")
    j = find_entity(e, "AXIS2_PLACEMENT_3D", -1)
    e[i] = "ADVANCED_BREP_SHAPE_REPRESENTATION('',(#%d),%s)" % (j + 1, e[i].rsplit(",", 1)[1].rstrip(")"))
    put("step-no-solid.step", step_text(e), "no solid or face")
    e = list(box); i = find_entity(e, "CLOSED_SHELL")
    e[i] = "CLOSED_SHELL('',())"
    put("step-empty-shell.step", step_text(e), "no solid or face")
    e = list(box); i = find_entity(e, "LINE")
    k = find_entity(e, "CARTESIAN_POINT")
    e[i] = "B_SPLINE_CURVE_WITH_KNOTS('',2000000000,(#%d,#%d),.UNSPECIFIED.,.F.,.F.,(1,1),(0.,1.),.UNSPECIFIED.)" % (k + 1, k + 1)
    put("step-bspline-absurd-degree.step", step_text(e), "B-spline degree 2000000000")
    e = list(box); i = find_entity(e, "LINE")
    e[i] = ("B_SPLINE_CURVE_WITH_KNOTS('',1,(#%d,#%d),.UNSPECIFIED.,.F.,.F.,(2,1000000000,2),(0.,0.5,1.),"
            ".UNSPECIFIED.)" % (k + 1, k + 1))
    put("step-bspline-absurd-multiplicities.step", step_text(e), "knot multiplicities")
    e = list(box); i = find_entity(e, "EDGE_CURVE")
    e[i] = e[i].replace(e[i].split(",")[3], "#99999")
    put("step-dangling-reference.step", step_text(e), "Unresolved Reference", "#99999")
    put("step-huge-coordinates.step", step_text(step_box(scale=1e300)), "read only in part", "failed to transfer")
    put("step-absurd-size.step", step_text(step_box(scale=1e9)), "bounding box", "across")
    e = list(box); e[0] = "APPLICATION_CONTEXT(" + "(" * 20000 + ")" * 20000 + ")"
    put("step-deeply-nested.step", step_text(e), "entity #1", "malformed")
    # IGES: a line entity alone (no face), then one broken thing each.
    line = [(110, "110,0.,0.,0.,10.,0.,0.;")]
    put("iges-line-only.iges", iges_text(line), "no solid or face")
    put("iges-no-terminate.iges", iges_text(line, drop_terminate=True), "truncated")
    put("iges-not-iges.igs", "this is not an IGES file\n" * 20, "not an IGES file")

    def garbage_type(d):
        d[0] = "  ab#cd!" + d[0][8:]
    put("iges-bad-directory.iges", iges_text(line, d_edit=garbage_type), "directory entry 1", "not an integer")

    def pointer_past(d):
        d[0] = d[0][:8] + "%8d" % 999999 + d[0][16:]
    put("iges-directory-pointer-past-end.iges", iges_text(line, d_edit=pointer_past), "parameter pointer 999999")

    def count_past(d):
        d[1] = d[1][:24] + "%8d" % 99999999 + d[1][32:]
    put("iges-directory-count-huge.iges", iges_text(line, d_edit=count_past), "parameter record count 99999999")
    put("iges-odd-directory.iges", iges_text(line, d_edit=lambda d: d.pop()), "odd number")
    put("iges-bspline-absurd-count.iges",
        iges_text([(126, "126,2000000000,3,0,0,1,0,0.,0.,0.,0.,1.,1.,1.,1.;")]), "B-spline", "2000000000")
    put("iges-garbage-parameters.iges", iges_text([(110, "110,abc,@@,0.,1H,;")]), "entity D1", "malformed")
    # BREP: OCCT's text format.
    put("brep-binary-garbage.brep", bytes((i * 37 + 11) % 256 for i in range(4096)), "not a BREP file")
    put("brep-vertex-only.brep", BREP_VERTEX, "no solid or face")
    put("brep-empty-compound.brep", BREP_EMPTY_COMPOUND, "no solid or face")
    put("brep-absurd-counts.brep", BREP_VERTEX.replace("Locations 0", "Locations 2000000000"),
        "Locations", "2000000000")
    put("brep-truncated.brep", BREP_VERTEX[: len(BREP_VERTEX) - 30], "truncated BREP")
    put("brep-garbage-tshape.brep", BREP_VERTEX.replace("Ve\n", "Zz\n"), "OCCT failed reading it")
    # Found by scripts/fuzz.sh (mutated BREP seeds, minimized): OCCT 7.6's BREP reader dereferences
    # a null curve here (SIGSEGV). The reading child dies; ofs reports it in one line.
    put("brep-occt-segfault.brep", "CASCADE Topology V1, (c) Matra-Datavision\nLocations 0\nCurve2ds 16\n" +
        "1 0 0 0 1 \n1 0 0 1 0 \n1 1 0 0 1 \n1 0 1 1 0 \n" * 4 + "Curves 16\n7 0 0  1 2 2  "
        "1.7956650000000001 3.3199999999999998 0.84999999999999998  1.9370430000000001 4.75 1.1801410000000001 \n"
        " 0 2 1 2\n 0 8 1 8\nTShapes 41\n+1 0 \n", "OCCT crashed reading it", "signal 11")

    for name, words in FUZZ_FOUND.items():
        if not os.path.exists(os.path.join(OUT, name)):
            sys.exit("make_bad_corpus: %s listed in FUZZ_FOUND but missing from %s" % (name, OUT))
        expected[name] = words

    with open(os.path.join(OUT, "EXPECTED.tsv"), "w") as f:
        f.write("# file<TAB>words the one-line error must contain ('|' separated); generated by "
                "scripts/make_bad_corpus.py\n")
        for name in sorted(expected):
            if name.endswith(".bin"):
                continue  # an external buffer used by a .gltf, not a scene
            f.write("%s\t%s\n" % (name, "|".join(w for w in expected[name] if w)))
    print("make_bad_corpus: %d files in %s" % (len(expected), os.path.normpath(OUT)))


if __name__ == "__main__":
    main()

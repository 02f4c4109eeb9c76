// CAD import: STEP (.step, .stp), IGES (.iges, .igs) and BREP (.brep) files, read and
// tessellated by OpenCASCADE (OCCT 7.6) into a Scene. OCCT lives only in cad_load.cpp.
#pragma once
#include <string>

#include "geometry/scene.h"

namespace ofs {

struct CadOptions {
  // Absolute chordal deflection of the tessellation, in metres (how far a triangle may lie from
  // the exact surface). 0 = the default: 0.001 x the diagonal of the model's bounding box.
  // Must be 0 or finite and > 0; a value below 1e-6 x the diagonal throws (it would ask for
  // an unbounded number of triangles).
  double deflection = 0.0;
  // Angular deflection in radians (the largest angle between the normals of neighbouring
  // triangles on a curved face); must be in (0, pi/2].
  double angular = 0.5;
  // Read in a forked child process (the default): an OCCT crash becomes an error, the child's
  // address space is capped (see load_cad) and it is killed past its time budget. false runs
  // OCCT in this process (for debugging; it then has none of those guarantees).
  bool isolate = true;
};

// Loads a STEP, IGES or BREP file (chosen by extension, any letter case).
// Inputs: path of a file; opt as above.
// Output: one Part per solid of each leaf shape of the assembly tree (STEP/IGES through XCAF,
// with the leaf's placement), or of the whole shape (BREP, or STEP/IGES when XCAF gives no
// tree); a free shell (in no solid) is a part too, and the free faces of a leaf (in no shell)
// are sewn into shells, each a part. Names: the product (label) name for a leaf that is one
// part, "NAME_k" for the k-th part of a leaf that gives several, "solid_N" / "shell_N" /
// "faces_N" when the file names nothing (unique names come later, in load_scene). Each face's
// triangulation (BRepMesh_IncrementalMesh at the deflection) is copied as is, winding flipped on
// reversed faces, so solids come out closed with outward counter-clockwise triangles; nothing
// is welded. A closed part whose triangles come out inside-out (a sewn shell) is turned, with a
// note. Units: metres. STEP/IGES are converted from the file's unit; BREP has none and is read as
// millimetres (OCCT's convention). Frame: CAD data is Z-up; each part's `transform` is the leaf's
// placement followed by a -90 degree turn about X (x, y, z) -> (x, z, -y), to glTF's +Y up;
// mesh vertices stay in the part's own frame (a placement with a scale or a mirror is baked into
// the vertices instead). scene.deflection = the deflection used (m); notes say the unit, the
// Z-up turn, the deflection, and anything ignored (colours, entities of unknown types, faces
// that did not tessellate).
// Not done here: names made unique, MeshInfo, finalize (load_scene does them).
// Degenerate input: a file OCCT cannot read, reads only in part (a syntax or entity failure, a
// transfer root or entity that fails), or that holds no solid and no face throws; so does an
// empty file, more than 512 MiB, more than 20 million entities, absurd counts (checked before
// OCCT reads the file: truncation, the IGES directory and its B-spline pole counts, BREP section
// counts; before it transfers the STEP model: B-spline degrees and knot multiplicities), a
// model with a non-finite or larger than 1e6 m bounding box, or more than 50 million triangles.
// Cost: OCCT's parse and transfer (about 0.3 s per MB of STEP here), sewing free faces (IGES:
// about 0.15 s for 200 faces), tessellation (grows as 1 / deflection), and a fork. (Linking
// OCCT costs every program that links ofs_geometry about 0.1 s and 30 MB at start-up.)
// Isolated, the child runs with its address space capped at max(2 GiB, 64 x the file size) and
// is killed after 5 s + 5 s per MB of file (4 times that when a deflection is given): such a
// file throws, in one line.
// Throws ofs::Error("<path>: <problem>"), one line. Safe on untrusted input (isolated).
// Example: Scene s = load_cad("bolt.step", CadOptions{0.0001});  // 0.1 mm deflection
Scene load_cad(const std::string& path, const CadOptions& opt = CadOptions{});

}  // namespace ofs

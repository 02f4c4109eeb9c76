// CAD import through OpenCASCADE: our own pre-checks on the file's bytes (size, header, IGES
// directory, BREP section counts), then in a forked child: OCCT reads the file (XCAF for STEP
// and IGES, so the assembly tree, names and placements come through), the entity model is
// checked before transfer (fails, B-spline degrees and knot multiplicities), the transfer is
// checked (fails, roots without a shape), free faces are sewn, everything is tessellated once
// with BRepMesh_IncrementalMesh and each face's triangles are copied into the parts. The child
// sends the parts back through a pipe; a crash, the address-space cap or the time budget there
// becomes one error line here.
#include "geometry/io/cad_load.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <new>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Check.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <Message_PrinterOStream.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <StepGeom_BSplineCurveWithKnots.hxx>
#include <StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve.hxx>
#include <StepGeom_BSplineSurfaceWithKnots.hxx>
#include <StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface.hxx>
#include <TColStd_HArray1OfInteger.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <Transfer_Binder.hxx>
#include <Transfer_TransientProcess.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>

#include "geometry/error.h"
#include "geometry/mesh_topology.h"
#include "geometry/sanitizer.h"

namespace ofs {
namespace {

namespace fs = std::filesystem;

constexpr bool kSanitized = kAddressSanitizer;  // geometry/sanitizer.h

constexpr std::uintmax_t kMaxFileBytes = 512ull << 20;
constexpr int kMaxEntities = 20'000'000;
constexpr std::size_t kMaxTriangles = 50'000'000;
constexpr double kMaxModelSize = 1e6;       // metres: a bounding box larger than this is refused
constexpr double kMinRelDeflection = 1e-6;  // x the diagonal: finer deflections are refused
constexpr int kMaxDegree = 25;              // Geom_BSplineCurve::MaxDegree()
constexpr std::size_t kMaxSewnFaces = 20000;
constexpr double kUnit = 0.001;  // OCCT works in millimetres here; the scene in metres

enum class Format { Step, Iges, Brep };

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

const char* format_name(Format f) { return f == Format::Step ? "STEP" : f == Format::Iges ? "IGES" : "BREP"; }

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

// One line, printable ASCII/UTF-8 bytes only, at most 200 characters.
std::string clean_text(const std::string& s, std::size_t max = 200) {
  std::string out;
  for (char c : s) {
    if (out.size() >= max) {
      out += "...";
      break;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    out += (u < 0x20 || u == 0x7f) ? ' ' : c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  while (!out.empty() && out.front() == ' ') out.erase(out.begin());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Pre-checks on the bytes, before OCCT sees the file (in this process, cheap).

std::string read_file(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(in.gcount()) != size) throw Error(path + ": read error");
  return bytes;
}

void check_step_bytes(const std::string& path, const std::string& b) {
  std::size_t i = 0;
  if (b.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
  if (b.compare(i, 12, "ISO-10303-21") != 0)
    throw Error(path + ": not a STEP file (it does not start with ISO-10303-21)");
  if (b.find("DATA", i) == std::string::npos) throw Error(path + ": STEP file has no DATA section");
  // The last statement of a complete file: anything cut off before it is truncated.
  const std::size_t end = b.rfind("END-ISO-10303-21");
  if (end == std::string::npos) throw Error(path + ": truncated STEP file (no END-ISO-10303-21)");
}

// IGES: fixed 80-column records, the section letter in column 73 (S, G, D, P, T; C = compressed
// ASCII, which OCCT does not read). The directory (D) has two records per entity: its type,
// parameter pointer and parameter record count are checked against the parameter (P) section,
// and a B-spline curve (126) or surface (128) must have parameters for the poles it declares,
// so that no count OCCT would allocate for can exceed what the file holds.
void check_iges_bytes(const std::string& path, const std::string& b) {
  std::vector<std::string> lines;
  {
    std::size_t pos = 0;
    while (pos < b.size()) {
      std::size_t nl = b.find('\n', pos);
      if (nl == std::string::npos) nl = b.size();
      std::string line = b.substr(pos, nl - pos);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      lines.push_back(std::move(line));
      pos = nl + 1;
    }
  }
  while (!lines.empty() && lines.back().find_first_not_of(" \t") == std::string::npos) lines.pop_back();
  if (lines.empty()) throw Error(path + ": empty file");
  std::vector<std::string> d, p;
  std::string g;  // the global section's text (its first parameter may redefine the delimiter)
  bool have_s = false, have_g = false, have_t = false;
  char last = 'S';
  const std::string order = "SGDPT";
  for (std::size_t n = 0; n < lines.size(); ++n) {
    const std::string& l = lines[n];
    if (l.size() < 73)
      throw Error(path + ": not an IGES file (line " + std::to_string(n + 1) + " has no section letter in column 73)");
    const char s = l[72];
    if (s == 'C' || s == 'B') throw Error(path + ": compressed or binary IGES is not supported");
    const std::size_t k = order.find(s);
    if (k == std::string::npos)
      throw Error(path + ": not an IGES file (line " + std::to_string(n + 1) + ": section letter '" +
                  clean_text(std::string(1, s)) + "' in column 73)");
    if (k < order.find(last)) throw Error(path + ": IGES sections out of order at line " + std::to_string(n + 1));
    last = s;
    if (s == 'S') have_s = true;
    if (s == 'G') have_g = true;
    if (s == 'T') have_t = true;
    if (s == 'G') g += l.substr(0, 72);
    if (s == 'D') d.push_back(l);
    if (s == 'P') p.push_back(l);
  }
  if (!have_s && !have_g) throw Error(path + ": not an IGES file (no start or global section)");
  if (!have_t) throw Error(path + ": truncated IGES file (no terminate section)");
  if (d.empty()) throw Error(path + ": IGES file has no directory entries (no entities)");
  if (d.size() % 2 != 0)
    throw Error(path + ": IGES directory section has an odd number of records (" + std::to_string(d.size()) +
                "), truncated or corrupt");
  auto field = [&](const std::string& l, int k, std::size_t entry, long& v) {
    const std::string f = l.substr(static_cast<std::size_t>(k) * 8, 8);
    const std::size_t a = f.find_first_not_of(' ');
    if (a == std::string::npos) {
      v = 0;
      return;
    }
    const std::size_t z = f.find_last_not_of(' ');
    const std::string t = f.substr(a, z - a + 1);
    char* end = nullptr;
    errno = 0;
    v = std::strtol(t.c_str(), &end, 10);
    if (*end != '\0' || errno != 0)
      throw Error(path + ": IGES directory entry " + std::to_string(2 * entry + 1) + ": field " +
                  std::to_string(k + 1) + " '" + clean_text(t) + "' is not an integer");
  };
  const long np = static_cast<long>(p.size());
  const char delim = g.size() >= 3 && g[0] == '1' && (g[1] == 'H' || g[1] == 'h') ? g[2] : ',';
  for (std::size_t e = 0; e < d.size() / 2; ++e) {
    long type = 0, pointer = 0, type2 = 0, count = 0;
    field(d[2 * e], 0, e, type);
    field(d[2 * e], 1, e, pointer);
    field(d[2 * e + 1], 0, e, type2);
    field(d[2 * e + 1], 3, e, count);
    const std::string what =
        path + ": IGES directory entry " + std::to_string(2 * e + 1) + " (type " + std::to_string(type) + ")";
    if (type < 0 || type > 9999 || type2 != type)
      throw Error(what + ": bad entity type (record 2 says " + std::to_string(type2) + ")");
    if (type == 0) continue;  // a null entity
    if (pointer < 1 || pointer > np)
      throw Error(what + ": parameter pointer " + std::to_string(pointer) + " outside the " + std::to_string(np) +
                  " parameter records");
    if (count < 1 || count > np - pointer + 1)
      throw Error(what + ": parameter record count " + std::to_string(count) + " runs past the parameter section");
    if ((type != 126 && type != 128) || delim != ',') continue;
    // The entity's parameters (columns 1-64 of its records), default delimiters.
    std::string text;
    for (long r = pointer; r < pointer + count; ++r) text += p[static_cast<std::size_t>(r - 1)].substr(0, 64);
    std::vector<long> ints;
    std::size_t params = 1;
    for (char c : text) params += (c == ',');
    std::istringstream in(text);
    std::string tok;
    for (int k = 0; k < 5 && std::getline(in, tok, ','); ++k) {
      char* end = nullptr;
      ints.push_back(std::strtol(tok.c_str(), &end, 10));
    }
    auto bad = [&](const std::string& why) { throw Error(what + ": B-spline " + why); };
    if (type == 126 && ints.size() >= 3) {
      const long k = ints[1], m = ints[2];
      if (m < 1 || m > kMaxDegree) bad("degree " + std::to_string(m));
      if (k < m || k > static_cast<long>(params))
        bad("upper index " + std::to_string(k) + " for " + std::to_string(params) + " parameters");
      if ((k + m + 2) + 4 * (k + 1) > static_cast<long>(params))
        bad("declares " + std::to_string(k + 1) + " poles but has only " + std::to_string(params) + " parameters");
    }
    if (type == 128 && ints.size() >= 5) {
      const long k1 = ints[1], k2 = ints[2], m1 = ints[3], m2 = ints[4];
      if (m1 < 1 || m1 > kMaxDegree || m2 < 1 || m2 > kMaxDegree)
        bad("degree " + std::to_string(m1) + " x " + std::to_string(m2));
      if (k1 < m1 || k2 < m2 || k1 > static_cast<long>(params) || k2 > static_cast<long>(params) ||
          (k1 + 1) * (k2 + 1) * 4 > static_cast<long>(params))
        bad("declares " + std::to_string(k1 + 1) + " x " + std::to_string(k2 + 1) + " poles but has only " +
            std::to_string(params) + " parameters");
    }
  }
}

// BREP (text): "DBRep_DrawableShape" and/or "CASCADE Topology V1|V2|V3", then sections whose
// headers carry a count ("Locations 3", "Curves 12", ...); each is checked against the file size.
void check_brep_bytes(const std::string& path, const std::string& b) {
  const std::size_t head = b.find("CASCADE Topology V");
  if (head == std::string::npos || head > 64) throw Error(path + ": not a BREP file (no 'CASCADE Topology' header)");
  static const char* const kSections[] = {
      "Locations", "Curve2ds",       "Curves", "Polygon3D", "PolygonOnTriangulations",
      "Surfaces",  "Triangulations", "TShapes"};
  std::istringstream in(b);
  std::string line;
  int found = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    for (const char* s : kSections) {
      const std::size_t n = std::strlen(s);
      if (line.compare(0, n, s) != 0 || line.size() <= n || line[n] != ' ') continue;
      const std::string v = line.substr(n + 1);
      char* end = nullptr;
      errno = 0;
      const long long count = std::strtoll(v.c_str(), &end, 10);
      if (end == v.c_str() || errno != 0 || count < 0 || static_cast<unsigned long long>(count) > b.size() / 2)
        throw Error(path + ": BREP section '" + s + "' declares " + clean_text(v, 40) + " items, more than the file (" +
                    std::to_string(b.size()) + " bytes) can hold");
      ++found;
    }
  }
  if (found == 0) throw Error(path + ": BREP file has no sections (truncated?)");
  if (b.find("TShapes") == std::string::npos) throw Error(path + ": truncated BREP file (no TShapes section)");
  // The file ends with the root shape: orientation, shape index, location index ("+1 0"), then
  // for files written by Draw a line "0". OCCT reads a file cut before the root forever.
  auto is_root = [](const std::string& line) {
    std::istringstream in(line);
    std::string orient;
    long long location = -1;
    if (!(in >> orient >> location) || !(in >> std::ws).eof() || location < 0 || orient.size() < 2) return false;
    return std::string("+-ie").find(orient[0]) != std::string::npos &&
           orient.find_first_not_of("0123456789", 1) == std::string::npos;
  };
  bool root = false;
  std::size_t end = b.size();
  for (int k = 0; k < 4 && !root && end > 0; ++k) {
    const std::size_t z = b.find_last_not_of(" \t\r\n", end - 1);
    if (z == std::string::npos) break;
    const std::size_t a = b.find_last_of('\n', z);
    const std::size_t from = a == std::string::npos ? 0 : a + 1;
    const std::string line = b.substr(from, z - from + 1);
    root = is_root(line);
    if (line.find_first_not_of("0123456789 \t") != std::string::npos) break;  // neither "0" nor the root
    end = from;
  }
  if (!root) throw Error(path + ": truncated BREP file (it does not end with its root shape)");
}

// ---------------------------------------------------------------------------------------------
// In the child (or in process): OCCT.

// Collects OCCT's fail messages (and prints nothing).
class FailCollector : public Message_Printer {
 public:
  mutable std::vector<std::string> fails;

 protected:
  void send(const TCollection_AsciiString& text, const Message_Gravity gravity) const override {
    if (gravity >= Message_Fail && fails.size() < 8) fails.push_back(clean_text(text.ToCString()));
  }
};

Handle(FailCollector) quiet_messenger() {
  static Handle(FailCollector) collector = [] {
    // OCCT's message texts (occt-misc): without them every check reads "Unknown message
    // invoked with the keyword ...".
    static const char* const kEnv[][2] = {{"CSF_XSMessage", "XSMessage"}, {"CSF_SHMessage", "SHMessage"}};
    for (const auto& e : kEnv) {
      const std::string dir = std::string("/usr/share/opencascade/resources/") + e[1];
      std::error_code ec;
      if (!std::getenv(e[0]) && fs::is_directory(dir, ec)) ::setenv(e[0], dir.c_str(), 0);
    }
    const Handle(Message_Messenger)& m = Message::DefaultMessenger();
    m->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    Handle(FailCollector) c = new FailCollector();
    m->AddPrinter(c);
    return c;
  }();
  collector->fails.clear();
  return collector;
}

std::string name_of(const TDF_Label& label) {
  Handle(TDataStd_Name) n;
  if (label.IsNull() || !label.FindAttribute(TDataStd_Name::GetID(), n)) return "";
  std::string s = clean_text(TCollection_AsciiString(n->Get()).ToCString());
  // XCAF names nameless shapes by their type: not a product name.
  static const std::set<std::string> kTypeNames = {"COMPOUND", "COMPSOLID", "SOLID",  "SHELL", "FACE",
                                                   "WIRE",     "EDGE",      "VERTEX", "SHAPE"};
  if (kTypeNames.count(s)) return "";
  return s;
}

struct Leaf {
  TopoDS_Shape shape;               // unlocated definition, in millimetres
  gp_Trsf placement;                // its placement in the file's world frame (millimetres)
  std::string name;                 // product or label name, or empty
  std::vector<std::string> groups;  // the assemblies above it, root first (Part::groups)
};

struct Reading {
  std::vector<Leaf> leaves;
  std::vector<std::string> notes;
  std::string unit_note;  // what the file said its length unit is
};

// OCCT 7.6 raises some checks whose text its message file lacks.
std::string check_text(const char* m) {
  std::string t = clean_text(m ? m : "");
  const std::string unknown = "Unknown message invoked with the keyword ";
  if (t.rfind(unknown, 0) == 0) t = "OCCT check " + t.substr(unknown.size()) + " failed";
  return t;
}

std::string entity_label(const Handle(Interface_InterfaceModel) & model, const Handle(Standard_Transient) & ent) {
  std::string s;
  try {
    Handle(TCollection_HAsciiString) l = model->StringLabel(ent);
    if (!l.IsNull()) s = l->ToCString();
    const std::string t = model->TypeName(ent, false) ? clean_text(model->TypeName(ent, false)) : "";
    if (!t.empty()) s += std::string(s.empty() ? "" : " ") + "(" + t + ")";
  } catch (const Standard_Failure&) {
  }
  std::string out;
  for (char c : clean_text(s, 80))
    if (c != ' ' || (!out.empty() && out.back() != ' ')) out += c;
  return out;
}

// Fails recorded while parsing, in the model's global check or on any entity: the file was
// read only in part.
void check_model(const std::string& path, Format f, const Handle(Interface_InterfaceModel) & model,
                 std::vector<std::string>& notes) {
  if (model.IsNull() || model->NbEntities() == 0) throw Error(path + ": " + format_name(f) + " file holds no entities");
  const int n = model->NbEntities();
  if (n > kMaxEntities)
    throw Error(path + ": " + std::to_string(n) + " entities, more than the " + std::to_string(kMaxEntities) +
                " allowed");
  int unknown = 0;
  const Handle(Interface_Check)& g = model->GlobalCheck(true);
  if (!g.IsNull() && g->HasFailed())
    throw Error(path + ": " + format_name(f) + " read failed: " + check_text(g->CFail(1)));
  for (int i = 1; i <= n; ++i) {
    const Handle(Interface_Check)& c = model->Check(i, true);
    if (!c.IsNull() && c->HasFailed())
      throw Error(path + ": entity " + entity_label(model, model->Value(i)) +
                  " is malformed: " + check_text(c->CFail(1)));
    if (model->IsErrorEntity(i))
      throw Error(path + ": entity " + entity_label(model, model->Value(i)) + " could not be read");
    unknown += model->IsUnknownEntity(i);
  }
  if (unknown)
    notes.push_back(std::to_string(unknown) + " " + format_name(f) + " entities of types OCCT does not know ignored");
}

// STEP B-splines: a degree or knot multiplicities that no valid curve has would make OCCT
// allocate arrays of their size at transfer.
void check_step_bsplines(const std::string& path, const Handle(Interface_InterfaceModel) & model) {
  auto sum = [](const Handle(TColStd_HArray1OfInteger) & a, int degree, long long& total) {
    total = 0;
    if (a.IsNull()) return true;
    for (int i = a->Lower(); i <= a->Upper(); ++i) {
      const int m = a->Value(i);
      if (m < 1 || m > degree + 1) return false;
      total += m;
    }
    return true;
  };
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(Standard_Transient)& e = model->Value(i);
    Handle(StepGeom_BSplineCurveWithKnots) c = Handle(StepGeom_BSplineCurveWithKnots)::DownCast(e);
    if (auto cr = Handle(StepGeom_BSplineCurveWithKnotsAndRationalBSplineCurve)::DownCast(e); !cr.IsNull()) {
      c = cr->BSplineCurveWithKnots();
      if (c.IsNull()) continue;
      if (cr->Degree() != c->Degree() || cr->NbControlPointsList() != c->NbControlPointsList()) c.Nullify();
    }
    if (!c.IsNull()) {
      long long total = 0;
      const int deg = c->Degree(), poles = c->NbControlPointsList();
      if (deg < 1 || deg > kMaxDegree)
        throw Error(path + ": entity " + entity_label(model, e) + ": B-spline degree " + std::to_string(deg));
      if (!sum(c->KnotMultiplicities(), deg, total) || total > static_cast<long long>(poles) + deg + 1)
        throw Error(path + ": entity " + entity_label(model, e) + ": knot multiplicities do not fit " +
                    std::to_string(poles) + " control points of degree " + std::to_string(deg));
      continue;
    }
    Handle(StepGeom_BSplineSurfaceWithKnots) s = Handle(StepGeom_BSplineSurfaceWithKnots)::DownCast(e);
    if (auto sr = Handle(StepGeom_BSplineSurfaceWithKnotsAndRationalBSplineSurface)::DownCast(e); !sr.IsNull())
      s = sr->BSplineSurfaceWithKnots();
    if (s.IsNull()) continue;
    const int du = s->UDegree(), dv = s->VDegree();
    const int pu = s->NbControlPointsListI(), pv = s->NbControlPointsListJ();
    long long tu = 0, tv = 0;
    if (du < 1 || du > kMaxDegree || dv < 1 || dv > kMaxDegree)
      throw Error(path + ": entity " + entity_label(model, e) + ": B-spline degree " + std::to_string(du) + " x " +
                  std::to_string(dv));
    if (!sum(s->UMultiplicities(), du, tu) || !sum(s->VMultiplicities(), dv, tv) ||
        tu > static_cast<long long>(pu) + du + 1 || tv > static_cast<long long>(pv) + dv + 1)
      throw Error(path + ": entity " + entity_label(model, e) + ": knot multiplicities do not fit " +
                  std::to_string(pu) + " x " + std::to_string(pv) + " control points");
  }
}

// After the transfer: any fail on an entity, or a root that gave no shape.
void check_transfer(const std::string& path, XSControl_Reader& reader) {
  const Handle(XSControl_WorkSession) ws = reader.WS();
  if (ws.IsNull() || ws->TransferReader().IsNull()) return;
  const Handle(Transfer_TransientProcess) tp = ws->TransferReader()->TransientProcess();
  if (tp.IsNull()) return;
  const Handle(Interface_InterfaceModel) model = reader.Model();
  const Interface_CheckIterator checks = tp->CheckList(true);
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& c = checks.Value();
    if (c.IsNull() || !c->HasFailed()) continue;
    std::string who;
    if (!c->Entity().IsNull() && !model.IsNull()) who = " entity " + entity_label(model, c->Entity());
    throw Error(path + ": read only in part:" + who + " failed to transfer: " + check_text(c->CFail(1)));
  }
  const int roots = reader.NbRootsForTransfer();
  for (int i = 1; i <= roots; ++i) {
    const Handle(Standard_Transient) root = reader.RootForTransfer(i);
    if (root.IsNull()) continue;
    const Handle(Transfer_Binder) b = tp->Find(root);
    if (b.IsNull() || !b->HasResult())
      throw Error(path + ": read only in part: transfer root " + std::to_string(i) + " of " + std::to_string(roots) +
                  (model.IsNull() ? "" : " (entity " + entity_label(model, root) + ")") + " gave no shape");
  }
}

void collect_xcaf(const Handle(XCAFDoc_ShapeTool) & tool, const TDF_Label& label, const gp_Trsf& parent,
                  const std::string& instance_name, Reading& out, int depth, const std::vector<std::string>& groups) {
  if (depth > 64) throw Error("assembly tree deeper than 64 levels");
  TDF_Label ref = label;
  gp_Trsf placement = parent;
  if (XCAFDoc_ShapeTool::IsReference(label)) {
    XCAFDoc_ShapeTool::GetReferredShape(label, ref);
    placement = parent * XCAFDoc_ShapeTool::GetLocation(label).Transformation();
  }
  std::string name = name_of(ref);
  if (name.empty()) name = instance_name;
  if (XCAFDoc_ShapeTool::IsAssembly(ref)) {
    TDF_LabelSequence comps;
    XCAFDoc_ShapeTool::GetComponents(ref, comps);
    std::vector<std::string> below = groups;
    below.push_back(name.empty() ? "assembly" : name);
    for (int i = 1; i <= comps.Length(); ++i)
      collect_xcaf(tool, comps.Value(i), placement, name_of(comps.Value(i)), out, depth + 1, below);
    return;
  }
  const TopoDS_Shape s = XCAFDoc_ShapeTool::GetShape(ref);
  if (s.IsNull()) return;
  Leaf leaf;
  leaf.placement = placement * s.Location().Transformation();
  leaf.shape = s.Located(TopLoc_Location());
  leaf.name = name;
  leaf.groups = groups;
  out.leaves.push_back(leaf);
}

template <class CafReader>
bool read_xcaf(const std::string& path, Format f, CafReader& reader, XSControl_Reader& base, Reading& out) {
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  struct Closer {
    Handle(XCAFApp_Application) app;
    Handle(TDocStd_Document) doc;
    ~Closer() {
      try {
        if (!doc.IsNull() && doc->IsOpened()) app->Close(doc);
      } catch (const Standard_Failure&) {
      }
    }
  } closer{app, doc};
  reader.SetColorMode(true);
  reader.SetNameMode(true);
  reader.SetLayerMode(false);
  // The readers' controllers define the statics: set the unit after the reader exists. OCCT
  // 7.6 applies both this and the document's length unit to IGES (the product of the two): keep
  // both at millimetres and scale ourselves.
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  XCAFDoc_DocumentTool::SetLengthUnit(doc, 1.0, UnitsMethods_LengthUnit_Millimeter);
  const IFSelect_ReturnStatus st = reader.ReadFile(path.c_str());
  if (st != IFSelect_RetDone) {
    std::string why = st == IFSelect_RetVoid ? "holds no entities" : "cannot be read (syntax errors)";
    throw Error(path + ": " + format_name(f) + " file " + why);
  }
  check_model(path, f, base.Model(), out.notes);
  if (f == Format::Step) check_step_bsplines(path, base.Model());
  if (f == Format::Step) {
    TColStd_SequenceOfAsciiString len, ang, sol;
    static_cast<STEPControl_Reader&>(base).FileUnits(len, ang, sol);
    if (len.Length() > 0) out.unit_note = std::string("file unit ") + len.Value(1).ToCString();
  } else if (auto m = Handle(IGESData_IGESModel)::DownCast(base.Model()); !m.IsNull()) {
    const Handle(TCollection_HAsciiString) u = m->GlobalSection().UnitName();
    if (!u.IsNull()) out.unit_note = std::string("file unit ") + clean_text(u->ToCString(), 20);
  }
  if (!reader.Transfer(doc)) return false;
  check_transfer(path, base);
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  TDF_LabelSequence roots;
  tool->GetFreeShapes(roots);
  for (int i = 1; i <= roots.Length(); ++i) collect_xcaf(tool, roots.Value(i), gp_Trsf(), "", out, 0, {});
  Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  TDF_LabelSequence cl;
  if (!colors.IsNull()) colors->GetColors(cl);
  if (cl.Length() > 0)
    out.notes.push_back(std::to_string(cl.Length()) + " colours in the file ignored (parts get the palette colours)");
  return !out.leaves.empty();
}

template <class PlainReader>
void read_plain(const std::string& path, Format f, Reading& out) {
  PlainReader reader;
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
    throw Error(path + ": " + format_name(f) + " file cannot be read (syntax errors)");
  check_model(path, f, reader.Model(), out.notes);
  reader.TransferRoots();
  check_transfer(path, reader);
  for (int i = 1; i <= reader.NbShapes(); ++i) {
    const TopoDS_Shape s = reader.Shape(i);
    if (s.IsNull()) continue;
    out.leaves.push_back({s.Located(TopLoc_Location()), s.Location().Transformation(), "", {}});
  }
  out.notes.push_back(std::string(format_name(f)) + ": no assembly tree or names (read without XCAF)");
}

Reading read_file_occt(const std::string& path, Format f) {
  Reading out;
  if (f == Format::Brep) {
    TopoDS_Shape shape;
    BRep_Builder builder;
    if (!BRepTools::Read(shape, path.c_str(), builder) || shape.IsNull())
      throw Error(path + ": BREP file cannot be read");
    out.leaves.push_back({shape.Located(TopLoc_Location()), shape.Location().Transformation(), "", {}});
    return out;
  }
  bool ok = false;
  if (f == Format::Step) {
    STEPCAFControl_Reader reader;
    ok = read_xcaf(path, f, reader, reader.ChangeReader(), out);
  } else {
    IGESCAFControl_Reader reader;
    ok = read_xcaf(path, f, reader, reader, out);
  }
  if (!ok) {
    out = Reading{};
    if (f == Format::Step)
      read_plain<STEPControl_Reader>(path, f, out);
    else
      read_plain<IGESControl_Reader>(path, f, out);
  }
  return out;
}

// One part to be: a solid, a free shell or a group of free faces of one leaf.
struct Item {
  TopoDS_Shape shape;
  const Leaf* leaf = nullptr;
  const char* kind = "solid";  // solid, shell, faces
};

void count_faces(const TopoDS_Shape& s, std::size_t& n) {
  for (TopExp_Explorer e(s, TopAbs_FACE); e.More(); e.Next()) ++n;
}

glm::dmat4 to_mat(const gp_Trsf& t, double unit) {
  glm::dmat4 m(1.0);
  for (int r = 1; r <= 3; ++r) {
    for (int c = 1; c <= 3; ++c) m[c - 1][r - 1] = t.Value(r, c);
    m[3][r - 1] = t.Value(r, 4) * unit;
  }
  return m;
}

// (x, y, z) -> (x, z, -y): Z-up CAD to glTF's +Y up, exactly (0 and +-1 entries).
glm::dmat4 z_up_to_y_up() {
  glm::dmat4 m(0.0);
  m[0][0] = 1.0;
  m[1][2] = -1.0;
  m[2][1] = 1.0;
  m[3][3] = 1.0;
  return m;
}

Scene load_in_process(const std::string& path, Format f, const CadOptions& opt) {
  static std::mutex occt_mutex;  // OCCT's statics (units, messenger, XCAF application) are global
  std::lock_guard<std::mutex> lock(occt_mutex);
  Handle(FailCollector) fails = quiet_messenger();
  Reading reading = read_file_occt(path, f);
  if (f == Format::Brep && !fails->fails.empty()) throw Error(path + ": BREP read failed: " + fails->fails.front());

  // Split leaves into items; sew each leaf's free faces into shells.
  std::vector<Item> items;
  std::size_t total_faces = 0, unsewn = 0;
  for (const Leaf& leaf : reading.leaves) {
    for (TopExp_Explorer e(leaf.shape, TopAbs_SOLID); e.More(); e.Next())
      items.push_back({e.Current(), &leaf, "solid"});
    for (TopExp_Explorer e(leaf.shape, TopAbs_SHELL, TopAbs_SOLID); e.More(); e.Next())
      items.push_back({e.Current(), &leaf, "shell"});
    std::vector<TopoDS_Shape> free_faces;
    for (TopExp_Explorer e(leaf.shape, TopAbs_FACE, TopAbs_SHELL); e.More(); e.Next())
      free_faces.push_back(e.Current());
    if (free_faces.size() == 1) {
      items.push_back({free_faces[0], &leaf, "faces"});
    } else if (free_faces.size() > kMaxSewnFaces) {
      TopoDS_Compound c;
      BRep_Builder b;
      b.MakeCompound(c);
      for (const TopoDS_Shape& s : free_faces) b.Add(c, s);
      items.push_back({c, &leaf, "faces"});
      unsewn += free_faces.size();
    } else if (!free_faces.empty()) {
      Bnd_Box box;
      for (const TopoDS_Shape& s : free_faces) BRepBndLib::Add(s, box, false);
      const double diag = box.IsVoid() ? 0.0 : std::sqrt(box.SquareExtent());
      BRepBuilderAPI_Sewing sewing(std::max(1e-6, 1e-5 * (std::isfinite(diag) ? diag : 0.0)));
      for (const TopoDS_Shape& s : free_faces) sewing.Add(s);
      sewing.Perform();
      const TopoDS_Shape sewn = sewing.SewedShape();
      for (TopExp_Explorer e(sewn, TopAbs_SHELL); e.More(); e.Next()) items.push_back({e.Current(), &leaf, "shell"});
      TopoDS_Compound rest;
      BRep_Builder b;
      b.MakeCompound(rest);
      bool any = false;
      for (TopExp_Explorer e(sewn, TopAbs_FACE, TopAbs_SHELL); e.More(); e.Next()) {
        b.Add(rest, e.Current());
        any = true;
      }
      if (any) items.push_back({rest, &leaf, "faces"});
    }
  }
  for (const Item& it : items) count_faces(it.shape, total_faces);
  if (items.empty() || total_faces == 0) throw Error(path + ": holds no solid or face");

  // The model's size (placed shapes, exact geometry, in millimetres), and the deflection.
  TopoDS_Compound all;
  BRep_Builder builder;
  builder.MakeCompound(all);
  Bnd_Box box;
  for (const Item& it : items) {
    builder.Add(all, it.shape);
    // Tight boxes of the edges (the quick box of a B-spline face, from its poles, can be twice
    // the size; the tight box of its surface costs more than the tessellation).
    const TopoDS_Shape placed = it.shape.Moved(TopLoc_Location(it.leaf->placement));
    bool any_edge = false;
    for (TopExp_Explorer e(placed, TopAbs_EDGE); e.More(); e.Next()) {
      BRepBndLib::AddOptimal(e.Current(), box, false, false);
      any_edge = true;
    }
    if (!any_edge) BRepBndLib::Add(placed, box, false);
  }
  if (box.IsVoid()) throw Error(path + ": holds no geometry (empty bounding box)");
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  const double diag = std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + (z1 - z0) * (z1 - z0)) * kUnit;
  if (!std::isfinite(diag) || diag > kMaxModelSize)
    throw Error(path + ": the model's bounding box is " + (std::isfinite(diag) ? fmt(diag) + " m" : "infinite") +
                " across (unbounded or absurd geometry)");
  if (!(diag > 0.0)) throw Error(path + ": the model has zero size");
  const double deflection = opt.deflection > 0.0 ? opt.deflection : 1e-3 * diag;
  if (deflection < kMinRelDeflection * diag)
    throw Error(path + ": deflection " + fmt(deflection) + " m is too fine for a model " + fmt(diag) +
                " m across (at least " + fmt(kMinRelDeflection * diag) + " m)");

  BRepTools::Clean(all);  // stored triangulations (BREP files carry some) would be kept if fine enough
  IMeshTools_Parameters params;
  params.Deflection = deflection / kUnit;
  params.Angle = opt.angular;
  params.InParallel = false;  // parallel meshing gives slightly different triangles run to run
  params.Relative = false;
  BRepMesh_IncrementalMesh mesher(all, params);

  Scene scene;
  scene.deflection = deflection;
  const glm::dmat4 zup = z_up_to_y_up();
  std::map<const Leaf*, int> per_leaf, index_in_leaf;
  for (const Item& it : items) ++per_leaf[it.leaf];
  std::map<std::string, int> unnamed;
  std::size_t triangles = 0, untessellated = 0;
  for (const Item& it : items) {
    Part part;
    const Leaf& leaf = *it.leaf;
    const int k = ++index_in_leaf[it.leaf];
    if (leaf.name.empty())
      part.name = std::string(it.kind) + "_" + std::to_string(++unnamed[it.kind]);
    else
      part.name = per_leaf[it.leaf] == 1 ? leaf.name : leaf.name + "_" + std::to_string(k);
    part.groups = leaf.groups;
    const gp_Trsf& pl = leaf.placement;
    const bool rigid = std::abs(pl.ScaleFactor() - 1.0) < 1e-12 && !pl.IsNegative();
    part.transform = rigid ? zup * to_mat(pl, kUnit) : zup;
    for (TopExp_Explorer e(it.shape, TopAbs_FACE); e.More(); e.Next()) {
      const TopoDS_Face& face = TopoDS::Face(e.Current());
      TopLoc_Location loc;
      const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
      if (tri.IsNull() || tri->NbTriangles() == 0) {
        ++untessellated;
        continue;
      }
      const gp_Trsf t = rigid ? loc.Transformation() : pl * loc.Transformation();
      bool reversed = face.Orientation() == TopAbs_REVERSED;
      if (!rigid && pl.IsNegative()) reversed = !reversed;
      const int nn = tri->NbNodes();
      const std::size_t base = part.mesh.vertices.size();
      for (int i = 1; i <= nn; ++i) {
        const gp_Pnt p = tri->Node(i).Transformed(t);
        const glm::dvec3 v(p.X() * kUnit, p.Y() * kUnit, p.Z() * kUnit);
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
          throw Error(path + ": tessellation of part '" + part.name + "' has a non-finite vertex");
        part.mesh.vertices.push_back(v);
      }
      triangles += static_cast<std::size_t>(tri->NbTriangles());
      if (triangles > kMaxTriangles)
        throw Error(path + ": more than " + std::to_string(kMaxTriangles) + " triangles at deflection " +
                    fmt(deflection) + " m");
      for (int i = 1; i <= tri->NbTriangles(); ++i) {
        int a, b, c;
        tri->Triangle(i).Get(a, b, c);
        if (a < 1 || b < 1 || c < 1 || a > nn || b > nn || c > nn) continue;
        if (reversed) std::swap(b, c);
        part.mesh.triangles.emplace_back(base + a - 1, base + b - 1, base + c - 1);
      }
    }
    if (part.mesh.triangles.empty()) continue;
    // A closed part must enclose positive volume (outward normals); a sewn shell may come out
    // inside-out.
    if (compute_mesh_info(part.mesh).closed && signed_volume(part.mesh) < 0.0) {
      for (glm::uvec3& t : part.mesh.triangles) std::swap(t.y, t.z);
      scene.notes.push_back("part '" + part.name + "': closed " + it.kind + " was inside-out; turned");
    }
    scene.parts.push_back(std::move(part));
  }
  if (scene.parts.empty()) throw Error(path + ": no face could be tessellated");
  const std::string unit = reading.unit_note.empty() ? "" : " (" + reading.unit_note + ")";
  if (f == Format::Brep)
    scene.notes.push_back("BREP Z-up turned to glTF's +Y up; units: metres (BREP has no unit: read as millimetres)");
  else
    scene.notes.push_back(std::string(format_name(f)) + " Z-up turned to glTF's +Y up; units: metres" + unit);
  scene.notes.push_back("tessellated at deflection " + fmt(deflection) + " m" +
                        (opt.deflection > 0.0 ? "" : " (0.001 x the " + fmt(diag) + " m diagonal)") + ", angular " +
                        fmt(opt.angular) + " rad");
  for (const std::string& n : reading.notes) scene.notes.push_back(n);
  if (untessellated) scene.notes.push_back(std::to_string(untessellated) + " faces could not be tessellated; left out");
  if (unsewn) scene.notes.push_back(std::to_string(unsewn) + " free faces in one part, not sewn (too many)");
  return scene;
}

Scene load_guarded(const std::string& path, Format f, const CadOptions& opt) {
  try {
    return load_in_process(path, f, opt);
  } catch (const Error&) {
    throw;
  } catch (const Standard_Failure& e) {
    if (std::string(e.DynamicType()->Name()).find("OutOfMemory") != std::string::npos)
      throw Error(path + ": out of memory while reading it (OCCT)");
    const char* m = e.GetMessageString();
    throw Error(path + ": OCCT failed reading it (" + std::string(e.DynamicType()->Name()) +
                (m && *m ? ": " + clean_text(m, 120) : std::string()) + ")");
  } catch (const std::bad_alloc&) {
    throw Error(path + ": out of memory while reading it");
  } catch (const std::exception& e) {
    throw Error(path + ": OCCT failed reading it (" + clean_text(e.what(), 120) + ")");
  } catch (...) {
    throw Error(path + ": OCCT failed reading it (unknown exception)");
  }
}

// ---------------------------------------------------------------------------------------------
// The child process and its wire format: u8 ok; error: string; scene: f64 deflection, notes,
// parts (name, groups, 16 f64 transform, vertices, triangles).

struct Writer {
  std::string buf;
  template <class T>
  void pod(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf += s;
  }
};

struct ReaderBuf {
  const std::string& buf;
  std::size_t pos = 0;
  template <class T>
  T pod() {
    if (buf.size() - pos < sizeof(T)) throw std::runtime_error("short");
    T v;
    std::memcpy(&v, buf.data() + pos, sizeof v);
    pos += sizeof v;
    return v;
  }
  std::size_t count(std::size_t elem) {
    const auto n = pod<std::uint64_t>();
    if (elem == 0 || n > (buf.size() - pos) / elem) throw std::runtime_error("bad count");
    return static_cast<std::size_t>(n);
  }
  std::string str() {
    const std::size_t n = count(1);
    std::string s = buf.substr(pos, n);
    pos += n;
    return s;
  }
};

std::string encode(const Scene& s) {
  Writer w;
  w.pod<std::uint8_t>(1);
  w.pod(s.deflection);
  w.pod<std::uint64_t>(s.notes.size());
  for (const std::string& n : s.notes) w.str(n);
  w.pod<std::uint64_t>(s.parts.size());
  for (const Part& p : s.parts) {
    w.str(p.name);
    w.pod<std::uint64_t>(p.groups.size());
    for (const std::string& g : p.groups) w.str(g);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) w.pod(p.transform[c][r]);
    w.pod<std::uint64_t>(p.mesh.vertices.size());
    w.buf.append(reinterpret_cast<const char*>(p.mesh.vertices.data()), p.mesh.vertices.size() * sizeof(glm::dvec3));
    w.pod<std::uint64_t>(p.mesh.triangles.size());
    w.buf.append(reinterpret_cast<const char*>(p.mesh.triangles.data()), p.mesh.triangles.size() * sizeof(glm::uvec3));
  }
  return w.buf;
}

Scene decode(const std::string& path, const std::string& buf) {
  ReaderBuf r{buf};
  const auto ok = r.pod<std::uint8_t>();
  if (ok == 0) throw Error(r.str());
  Scene s;
  s.deflection = r.pod<double>();
  s.notes.resize(r.count(8));
  for (std::string& n : s.notes) n = r.str();
  s.parts.resize(r.count(8));
  for (Part& p : s.parts) {
    p.name = r.str();
    p.groups.resize(r.count(8));
    for (std::string& g : p.groups) g = r.str();
    for (int c = 0; c < 4; ++c)
      for (int row = 0; row < 4; ++row) p.transform[c][row] = r.pod<double>();
    p.mesh.vertices.resize(r.count(sizeof(glm::dvec3)));
    std::memcpy(p.mesh.vertices.data(), buf.data() + r.pos, p.mesh.vertices.size() * sizeof(glm::dvec3));
    r.pos += p.mesh.vertices.size() * sizeof(glm::dvec3);
    p.mesh.triangles.resize(r.count(sizeof(glm::uvec3)));
    std::memcpy(p.mesh.triangles.data(), buf.data() + r.pos, p.mesh.triangles.size() * sizeof(glm::uvec3));
    r.pos += p.mesh.triangles.size() * sizeof(glm::uvec3);
    for (const glm::uvec3& t : p.mesh.triangles)
      if (t.x >= p.mesh.vertices.size() || t.y >= p.mesh.vertices.size() || t.z >= p.mesh.vertices.size())
        throw Error(path + ": internal error: the reader sent an index out of range");
  }
  if (r.pos != buf.size()) throw Error(path + ": internal error: the reader sent trailing bytes");
  return s;
}

bool write_all(int fd, const std::string& s) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += static_cast<std::size_t>(n);
  }
  return true;
}

[[noreturn]] void child_main(int fd, const std::string& path, Format f, const CadOptions& opt, std::uintmax_t size,
                             pid_t parent) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);  // the parent died before prctl
  // A crash in OCCT kills this child and the parent reports the signal: no handler inherited
  // from the parent (a sanitizer's, libFuzzer's) may report it as the parent's own.
  for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGTRAP, SIGPIPE}) ::signal(sig, SIG_DFL);
  const int null = ::open("/dev/null", O_RDWR);
  if (null >= 0) {
    ::dup2(null, 0);
    ::dup2(null, 1);
    ::dup2(null, 2);
  }
  if (!kSanitized) {
    const rlim_t cap = static_cast<rlim_t>(std::max<std::uintmax_t>(2ull << 30, 64 * size));
    struct rlimit as {};
    if (::getrlimit(RLIMIT_AS, &as) == 0 && (as.rlim_cur == RLIM_INFINITY || as.rlim_cur > cap)) {
      as.rlim_cur = cap;
      ::setrlimit(RLIMIT_AS, &as);
    }
  }
  struct rlimit core = {0, 0};
  ::setrlimit(RLIMIT_CORE, &core);
  std::string out;
  try {
    out = encode(load_guarded(path, f, opt));
  } catch (const Error& e) {
    Writer w;
    w.pod<std::uint8_t>(0);
    w.str(e.what());
    out = w.buf;
  } catch (...) {
    Writer w;
    w.pod<std::uint8_t>(0);
    w.str(path + ": out of memory while reading it");
    out = w.buf;
  }
  ::_exit(write_all(fd, out) ? 0 : 1);
}

Scene load_isolated(const std::string& path, Format f, const CadOptions& opt, std::uintmax_t size) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(path + ": cannot start the CAD reader (pipe: " + std::strerror(errno) + ")");
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(path + ": cannot start the CAD reader (fork: " + std::strerror(errno) + ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], path, f, opt, size, parent);
  }
  ::close(fds[1]);
  const double mb = static_cast<double>(size) / (1 << 20);
  const double budget = (5.0 + 5.0 * mb) * (opt.deflection > 0.0 ? 4.0 : 1.0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(budget);
  std::string buf;
  bool timed_out = false;
  char chunk[1 << 16];
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    struct pollfd p = {fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min(left * 1000.0 + 1, 1e6)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    if (r == 0) continue;
    const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    buf.append(chunk, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw Error(path + ": reading and tessellating it took longer than " + fmt(budget) +
                " s (stopped; a coarser --deflection is faster)");
  if (WIFSIGNALED(st))
    throw Error(path + ": OCCT crashed reading it (signal " + std::to_string(WTERMSIG(st)) + ", " +
                clean_text(strsignal(WTERMSIG(st))) + ")");
  try {
    if (buf.empty()) throw std::runtime_error("nothing");
    return decode(path, buf);
  } catch (const Error&) {
    throw;
  } catch (const std::exception&) {
    throw Error(path + ": the CAD reader stopped without a result (out of memory?)");
  }
}

}  // namespace

Scene load_cad(const std::string& path, const CadOptions& opt) {
  const std::string ext = lower(fs::path(path).extension().string());
  Format f;
  if (ext == ".step" || ext == ".stp")
    f = Format::Step;
  else if (ext == ".iges" || ext == ".igs")
    f = Format::Iges;
  else if (ext == ".brep")
    f = Format::Brep;
  else
    throw Error(path + ": not a STEP, IGES or BREP file name");
  if (!(opt.deflection >= 0.0) || !std::isfinite(opt.deflection))
    throw Error(path + ": deflection must be a finite length >= 0");
  if (!(opt.angular > 0.0) || opt.angular > 1.5707963267948966)
    throw Error(path + ": angular deflection must be in (0, pi/2]");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory");
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  if (size == 0) throw Error(path + ": empty file");
  if (size > kMaxFileBytes)
    throw Error(path + ": file is " + std::to_string(size >> 20) + " MiB, more than the " +
                std::to_string(kMaxFileBytes >> 20) + " MiB CAD import limit");
  {
    const std::string bytes = read_file(path, size);
    if (bytes.find_first_not_of(" \t\r\n") == std::string::npos) throw Error(path + ": empty file (only white space)");
    if (f == Format::Step) check_step_bytes(path, bytes);
    if (f == Format::Iges) check_iges_bytes(path, bytes);
    if (f == Format::Brep) check_brep_bytes(path, bytes);
  }
  return opt.isolate ? load_isolated(path, f, opt, size) : load_guarded(path, f, opt);
}

}  // namespace ofs

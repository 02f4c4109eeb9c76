// Single-part mesh files through CGAL::IO::read_polygon_soup, with the counts checked first.
#include "geometry/io/mesh_io.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <sstream>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

#include "geometry/error.h"

namespace ofs {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// CGAL's OFF reader sizes its arrays by numbers in the file before reading anything (the
// header's counts, then each face's vertex count, cast from a double), so forged numbers would
// allocate without bound or convert out of range. This replays CGAL's scanner (the stream
// operations of File_header_OFF and File_scanner_OFF, CGAL 5.5) and checks every count and
// index before CGAL sees the file: vertex and face counts against the file size, each face's
// vertex count against the numbers on its line, each index against the vertex count.
// Binary OFF is checked the same way for the plain "OFF BINARY" layout; binary variants with
// colours, normals, textures or homogeneous coordinates, and n-dimensional OFF, are refused.
void skip_comment_off(std::istream& in) {  // CGAL::skip_comment_OFF
  char c;
  while ((in >> c) && c == '#') {
    while (in.get(c) && c != '\n') {
    }
  }
  if (in) in.putback(c);
}

std::string number_text(double d) {
  std::ostringstream s;
  s.precision(15);
  s << d;
  return s.str();
}

void check_off(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  auto fail = [&](const std::string& what) { throw Error(path + ": " + what); };
  char c = 0;
  while ((in >> c) && c == '#') {
    while (in.get(c) && c != '\n') {
    }
  }
  if (!in) fail("not an OFF file (no OFF header)");
  std::string keyword(1, c);
  while (keyword.size() < 41 && in.get(c) && std::isalnum(static_cast<unsigned char>(c))) keyword += c;
  std::size_t j = 0;
  bool prefixed = false, homogeneous = false, dimensional = false;
  if (keyword.compare(0, 2, "ST") == 0) j += 2, prefixed = true;
  if (j < keyword.size() && keyword[j] == 'C') ++j, prefixed = true;
  if (j < keyword.size() && keyword[j] == 'N') ++j, prefixed = true;
  if (j < keyword.size() && keyword[j] == '4') ++j, prefixed = homogeneous = true;
  if (j < keyword.size() && keyword[j] == 'n') ++j, dimensional = true;
  if (keyword.compare(j, std::string::npos, "OFF") != 0) fail("not an OFF file (no OFF header)");
  if (dimensional) fail("n-dimensional OFF ('" + keyword + "') is not supported");
  skip_comment_off(in);
  if (!(in >> c)) fail("OFF header is incomplete");
  const bool binary = !std::isdigit(static_cast<unsigned char>(c)) && c != '-' && c != '+';
  long long count[3] = {0, 0, 0};
  if (binary) {
    std::string word(1, c);
    while (word.size() < 41 && in.get(c) && std::isalnum(static_cast<unsigned char>(c))) word += c;
    if (word != "BINARY")
      fail("OFF header is incomplete (expected counts or BINARY, found '" + word.substr(0, 20) + "')");
    if (prefixed)
      fail("binary OFF with colours, normals, textures or homogeneous coordinates ('" + keyword +
           " BINARY') is not supported");
    if (c != '\n')
      while (in.get(c) && c != '\n') {
      }
    for (long long& n : count) {
      unsigned char b[4];
      if (!in.read(reinterpret_cast<char*>(b), 4)) fail("binary OFF header is truncated");
      n = static_cast<std::int32_t>(std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 |
                                    b[3]);
    }
  } else {
    in.putback(c);
    for (int k = 0; k < 3; ++k) {
      std::string token;
      if (!(in >> token)) fail("OFF header is incomplete");
      char* end = nullptr;
      errno = 0;
      count[k] = std::strtoll(token.c_str(), &end, 10);
      if (*end != '\0' || errno != 0 || count[k] < 0 || count[k] > 0x7fffffff)
        fail(std::string("bad ") +
             (k == 0   ? "vertex"
              : k == 1 ? "face"
                       : "edge") +
             " count '" + token.substr(0, 40) + "' in OFF header");
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (count[k] < 0)
      fail(std::string("bad ") + (k == 0 ? "vertex" : "face") + " count " + std::to_string(count[k]) +
           " in OFF header");
    // Every vertex and every face takes at least two bytes in any OFF variant.
    if (static_cast<std::uintmax_t>(count[k]) > file_size / 2)
      fail(std::string(k == 0 ? "vertex" : "face") + " count " + std::to_string(count[k]) +
           " in OFF header is more than the file can hold");
  }
  // CGAL doubles the edge count in an int (signed overflow past 2^30); the count is unused.
  if (count[2] < 0 || count[2] > 0x3fffffff)
    fail("bad edge count " + std::to_string(count[2]) + " in OFF header (0 to 2^30)");
  const long long nv = count[0], nf = count[1];
  if (binary) {
    auto i32 = [&](const std::string& what) {
      unsigned char b[4];
      if (!in.read(reinterpret_cast<char*>(b), 4)) fail("binary OFF is truncated (in " + what + ")");
      return static_cast<std::int32_t>(std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 |
                                       std::uint32_t(b[2]) << 8 | b[3]);
    };
    if (!in.ignore(nv * 12) || in.gcount() != nv * 12) fail("binary OFF is truncated (in the vertices)");
    for (long long f = 0; f < nf; ++f) {
      const std::string what = "face " + std::to_string(f);
      const std::int32_t k = i32(what);
      if (k < 0 || static_cast<std::uintmax_t>(k) > file_size / 4)
        fail(what + " has vertex count " + std::to_string(k) + ", more than the file can hold");
      for (std::int32_t e = 0; e < k; ++e) {
        const std::int32_t v = i32(what);
        if (v < 0 || v >= nv)
          fail(what + " uses vertex " + std::to_string(v) + ", but the file has " + std::to_string(nv) + " vertices");
      }
      const std::int32_t colours = i32(what);
      if (colours < 0 || colours > 4) fail(what + " has " + std::to_string(colours) + " colour components (at most 4)");
      if (!in.ignore(colours * 4) || in.gcount() != colours * 4) fail("binary OFF is truncated (in " + what + ")");
    }
    return;
  }
  std::string line;
  auto numbers = [&](std::vector<double>& e) {  // one line, as File_scanner_OFF reads it
    skip_comment_off(in);
    line.clear();
    std::getline(in, line);
    line = line.substr(0, line.find('#'));
    std::istringstream words(line);
    e.clear();
    double d;
    while (words >> d) e.push_back(d);
  };
  std::vector<double> e;
  const std::size_t coords = homogeneous ? 4 : 3;
  for (long long v = 0; v < nv; ++v) {
    numbers(e);
    if (e.size() < coords)
      fail("vertex " + std::to_string(v) + " has " + std::to_string(e.size()) + " numbers (needs " +
           std::to_string(coords) + "; truncated file?)");
  }
  for (long long f = 0; f < nf; ++f) {
    const std::string what = "face " + std::to_string(f);
    numbers(e);
    if (e.empty()) fail(what + " is missing (truncated file?)");
    if (!(e[0] >= 0 && e[0] == std::floor(e[0]) && e[0] <= double(e.size() - 1)))
      fail(what + " has vertex count " + number_text(e[0]) + ", but its line holds only " +
           std::to_string(e.size() - 1) + " more numbers");
    for (std::size_t k = 1; k <= static_cast<std::size_t>(e[0]); ++k)
      if (!(e[k] >= 0 && e[k] == std::floor(e[k]) && e[k] < double(nv)))
        fail(what + " uses vertex " + number_text(e[k]) + ", but the file has " + std::to_string(nv) + " vertices");
  }
}

// CGAL's PLY reader dereferences the last element for a "property" line, so a property before
// any "element" crashes it: check the header's structure (and element counts against the file
// size) before CGAL sees the file.
void check_ply_header(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  bool element = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    const std::string where = path + ": PLY header line " + std::to_string(n);
    if (n == 1) {
      if (key != "ply") throw Error(path + ": not a PLY file (no \"ply\" signature)");
    } else if (n == 2) {
      std::string format;
      words >> format;
      if (key != "format" || (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian"))
        throw Error(where + ": expected \"format ascii|binary_little_endian|binary_big_endian 1.0\"");
    } else if (key == "element") {
      std::string name, count;
      words >> name >> count;
      char* end = nullptr;
      errno = 0;
      unsigned long long c = std::strtoull(count.c_str(), &end, 10);
      if (count.empty() || count[0] == '-' || *end != '\0' || errno != 0)
        throw Error(where + ": bad element count '" + count + "'");
      if (c > file_size) throw Error(where + ": element count " + count + " is more than the file can hold");
      element = true;
    } else if (key == "property") {
      if (!element) throw Error(where + ": property before any element");
    } else if (key == "end_header") {
      return;
    } else if (key != "comment" && key != "obj_info" && !key.empty()) {
      throw Error(where + ": unknown keyword '" + key.substr(0, 40) + "'");
    }
    if (n > 100000) break;
  }
  throw Error(path + ": PLY header has no end_header");
}

// CGAL's OBJ reader fails without saying why (index 0, indices past the vertices, a number that
// overflows an int, a coordinate that is not a number), and silently drops what it cannot
// parse at the end of a face line: check "v" and "f" lines first, for one-line messages.
void check_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  long long vertices = 0, faces = 0;
  std::vector<std::pair<long long, long long>> positive;  // (line, index) checked at the end
  auto fail = [&](long long n, const std::string& what) {
    throw Error(path + ": line " + std::to_string(n) + ": " + what);
  };
  for (long long n = 1; std::getline(in, line); ++n) {
    std::istringstream words(line);
    std::string key;
    if (!(words >> key)) continue;
    if (key == "v") {
      for (int k = 0; k < 3; ++k) {
        std::string w;
        if (!(words >> w)) fail(n, "vertex has fewer than 3 coordinates");
        char* end = nullptr;
        const double d = std::strtod(w.c_str(), &end);
        if (end == w.c_str() || *end != '\0') fail(n, "vertex coordinate '" + w.substr(0, 40) + "' is not a number");
        if (!std::isfinite(d)) fail(n, "vertex coordinate '" + w.substr(0, 40) + "' is not finite");
      }
      ++vertices;
    } else if (key == "f") {
      std::string w;
      int count = 0;
      while (words >> w) {
        const std::string head = w.substr(0, w.find('/'));
        char* end = nullptr;
        errno = 0;
        const long long i = std::strtoll(head.c_str(), &end, 10);
        if (head.empty() || *end != '\0') fail(n, "face vertex '" + w.substr(0, 40) + "' is not an index");
        if (errno != 0 || i > 0x7fffffff || i < -0x7fffffff)
          fail(n, "face index " + head.substr(0, 40) + " is out of range");
        if (i == 0) fail(n, "face index 0 (OBJ indices start at 1)");
        if (i < 0 && -i > vertices)
          fail(n, "face index " + head + " refers before the first vertex (" + std::to_string(vertices) +
                      " vertices so far)");
        if (i > 0) positive.emplace_back(n, i);
        ++count;
      }
      if (count < 3) fail(n, "face has " + std::to_string(count) + " vertices (a face needs at least 3)");
      ++faces;
    }
  }
  for (const auto& [n, i] : positive)
    if (i > vertices)
      fail(n, "face index " + std::to_string(i) + ", but the file has " + std::to_string(vertices) + " vertices");
  if (faces == 0) throw Error(path + ": no faces in the file");
}

// A binary STL must be exactly 84 + 50 * N bytes; CGAL would otherwise read it as ASCII.
void check_stl_size(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  char head[84];
  if (!in.read(head, 84)) return;  // too short for binary: CGAL tries ASCII
  std::string start(head, head + 80);
  std::size_t first = start.find_first_not_of(" \t\r\n");
  bool ascii = first != std::string::npos && start.compare(first, 5, "solid") == 0;
  std::uint32_t n = 0;
  std::memcpy(&n, head + 80, 4);
  if (!ascii && file_size != 84 + 50ull * n)
    throw Error(path + ": binary STL header says " + std::to_string(n) + " triangles, which needs " +
                std::to_string(84 + 50ull * n) + " bytes, but the file has " + std::to_string(file_size));
}

}  // namespace

Part load_mesh_file(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, not a mesh file");
  if (!fs::is_regular_file(path, ec)) throw Error(path + ": is not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  if (size == 0) throw Error(path + ": file is empty");
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".off" && ext != ".ply")
    throw Error(path + ": not a mesh file (expected .stl, .obj, .off or .ply)");
  if (ext == ".off") check_off(path, size);
  if (ext == ".stl") check_stl_size(path, size);
  if (ext == ".ply") check_ply_header(path, size);
  if (ext == ".obj") check_obj(path);

  std::vector<Epick::Point_3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    // CGAL picks the reader by the extension in lower case; read through a lower-case
    // extension so "PART.STL" works too.
    if (fs::path(path).extension().string() == ext) {
      ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
    } else {
      std::ifstream in(path, std::ios::binary);
      if (ext == ".stl")
        ok = CGAL::IO::read_STL(in, points, polygons);
      else if (ext == ".obj")
        ok = CGAL::IO::read_OBJ(in, points, polygons);
      else if (ext == ".off")
        ok = CGAL::IO::read_OFF(in, points, polygons);
      else
        ok = CGAL::IO::read_PLY(in, points, polygons);
    }
  } catch (const std::bad_alloc&) {
    throw Error(path + ": counts in the file are too large to load");
  } catch (const std::length_error&) {
    throw Error(path + ": counts in the file are too large to load");
  } catch (const std::exception& e) {
    throw Error(path + ": cannot parse (" + std::string(e.what()) + ")");
  }
  if (!ok) throw Error(path + ": cannot parse as " + ext.substr(1) + " (malformed or truncated)");
  if (polygons.empty()) throw Error(path + ": no faces in the file");

  Part part;
  part.name = fs::path(path).stem().string();
  part.mesh.vertices.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    glm::dvec3 p(points[i].x(), points[i].y(), points[i].z());
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(path + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
    part.mesh.vertices.push_back(p);
  }
  if (points.size() > 0xffffffffull) throw Error(path + ": too many vertices (more than 2^32)");
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    const auto& poly = polygons[f];
    if (poly.size() < 3)
      throw Error(path + ": face " + std::to_string(f) + " has " + std::to_string(poly.size()) +
                  " vertices (a face needs at least 3)");
    for (std::size_t v : poly)
      if (v >= points.size())
        throw Error(path + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) + ", but the file has " +
                    std::to_string(points.size()) + " vertices");
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) part.mesh.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
  }
  return part;
}

}  // namespace ofs

// Single-part mesh files through CGAL::IO::read_polygon_soup, with the counts checked first.
#include "geometry/mesh_io.h"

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

// CGAL's OFF reader resizes its arrays to the header's counts before reading anything, so a
// forged header would allocate without bound: check the counts against the file size first
// (every vertex and every face takes at least two bytes in any OFF variant).
void check_off_header(const std::string& path, std::uintmax_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::string token;
  std::vector<std::string> tokens;
  while (tokens.size() < 4 && in >> token) {
    if (token[0] == '#') {
      std::string rest;
      std::getline(in, rest);
      continue;
    }
    tokens.push_back(token);
  }
  if (tokens.empty() || tokens[0].size() < 3 || tokens[0].compare(tokens[0].size() - 3, 3, "OFF") != 0)
    throw Error(path + ": not an OFF file (no OFF header)");
  if (tokens.size() >= 2 && tokens[1] == "BINARY") return;  // counts are binary; CGAL reads them
  if (tokens.size() < 4) throw Error(path + ": OFF header is incomplete");
  for (int k = 1; k <= 2; ++k) {
    char* end = nullptr;
    errno = 0;
    long long n = std::strtoll(tokens[k].c_str(), &end, 10);
    if (*end != '\0' || errno != 0 || n < 0)
      throw Error(path + ": bad " + (k == 1 ? "vertex" : "face") + " count '" + tokens[k] + "' in OFF header");
    if (static_cast<std::uintmax_t>(n) > file_size / 2)
      throw Error(path + ": " + (k == 1 ? "vertex" : "face") + " count " + tokens[k] +
                  " in OFF header is more than the file can hold");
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
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(path + ": cannot read (" + ec.message() + ")");
  if (size == 0) throw Error(path + ": file is empty");
  const std::string ext = lower_extension(path);
  if (ext != ".stl" && ext != ".obj" && ext != ".off" && ext != ".ply")
    throw Error(path + ": not a mesh file (expected .stl, .obj, .off or .ply)");
  if (ext == ".off") check_off_header(path, size);
  if (ext == ".stl") check_stl_size(path, size);
  if (ext == ".ply") check_ply_header(path, size);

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
      if (ext == ".stl") ok = CGAL::IO::read_STL(in, points, polygons);
      else if (ext == ".obj") ok = CGAL::IO::read_OBJ(in, points, polygons);
      else if (ext == ".off") ok = CGAL::IO::read_OFF(in, points, polygons);
      else ok = CGAL::IO::read_PLY(in, points, polygons);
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
        throw Error(path + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                    ", but the file has " + std::to_string(points.size()) + " vertices");
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      part.mesh.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
  }
  return part;
}

}  // namespace ofs

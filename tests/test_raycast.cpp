// Ray casts (geometry/raycast.h) against parts under general transforms: rotated, scaled unevenly,
// mirrored, and flattened (a singular transform): the hit (triangle and distance) is the one a
// plain reference finds on the part's world triangles (every vertex transformed, a plane and
// barycentric test of each triangle), for rays aimed at seeded points inside seeded triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "geometry/mesh_builders.h"
#include "geometry/raycast.h"
#include "geometry/scene.h"

using namespace ofs;

namespace {

Scene one_part(const glm::dmat4& transform, const glm::dvec3& translation) {
  Scene s;
  Part p;
  p.name = "p";
  p.mesh = make_torus(1.0, 0.35, 24, 12);
  p.transform = transform;
  p.translation = translation;
  s.parts.push_back(std::move(p));
  s.finalize();
  return s;
}

// The nearest triangle the ray meets (distance > 0) on the world triangles, by plane and
// barycentric coordinates: the reference.
std::optional<std::pair<std::uint32_t, double>> reference_hit(const Part& p, const Ray& ray) {
  std::optional<std::pair<std::uint32_t, double>> best;
  for (std::size_t f = 0; f < p.mesh.triangles.size(); ++f) {
    const glm::uvec3& t = p.mesh.triangles[f];
    const glm::dvec3 a = p.world_vertex(t.x), b = p.world_vertex(t.y), c = p.world_vertex(t.z);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double den = glm::dot(n, ray.direction);
    if (std::abs(den) < 1e-12 * glm::length(n)) continue;
    const double d = glm::dot(n, a - ray.origin) / den;
    if (!(d > 0.0)) continue;
    const glm::dvec3 x = ray.origin + d * ray.direction;
    const double area = glm::dot(n, n);
    const double u = glm::dot(glm::cross(c - b, x - b), n) / area, v = glm::dot(glm::cross(a - c, x - c), n) / area;
    if (u < 0.0 || v < 0.0 || u + v > 1.0) continue;
    if (!best || d < best->second) best = std::make_pair(std::uint32_t(f), d);
  }
  return best;
}

TEST(Raycast, HitsUnderRotatedScaledAndMirroredTransformsMatchThePlainReference) {
  const glm::dmat4 rotated = glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 2, 3)));
  const glm::dmat4 uneven = glm::scale(rotated, glm::dvec3(2.5, 0.4, 1.3));
  const glm::dmat4 mirrored = glm::scale(glm::translate(rotated, glm::dvec3(3, -1, 2)), glm::dvec3(-1.0, 1.0, 1.0));
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), bary(0.15, 0.35);
  int hits = 0;
  for (const glm::dmat4& m : {glm::dmat4(1.0), rotated, uneven, mirrored}) {
    const Scene s = one_part(m, glm::dvec3(0.25, -4.0, 7.5));
    const Part& p = s.parts[0];
    for (int k = 0; k < 60; ++k) {
      const glm::uvec3& t = p.mesh.triangles[std::size_t(rng() % p.mesh.triangles.size())];
      const double b1 = bary(rng), b2 = bary(rng);
      const glm::dvec3 aim = p.world_vertex(t.x) + b1 * (p.world_vertex(t.y) - p.world_vertex(t.x)) +
                             b2 * (p.world_vertex(t.z) - p.world_vertex(t.x));
      const glm::dvec3 from = aim + 12.0 * glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)));
      const Ray ray{from, glm::normalize(aim - from)};
      const auto got = raycast_part(s, 0, ray);
      const auto want = reference_hit(p, ray);
      ASSERT_EQ(bool(got), bool(want)) << k;
      if (!want) continue;
      ++hits;
      EXPECT_EQ(got->triangle, want->first) << k;
      EXPECT_NEAR(got->distance, want->second, 1e-9 * want->second) << k;
      EXPECT_LT(glm::length(got->point - (ray.origin + want->second * ray.direction)), 1e-9 * want->second) << k;
      // The same ray shifted by an extra translation meets the part moved by it.
      const glm::dvec3 extra(0.5, -0.25, 1.0);
      const auto moved = raycast_part(s, 0, Ray{ray.origin + extra, ray.direction}, extra);
      ASSERT_TRUE(moved);
      EXPECT_EQ(moved->triangle, got->triangle);
      EXPECT_NEAR(moved->distance, got->distance, 1e-9 * got->distance);
    }
  }
  EXPECT_EQ(hits, 4 * 60) << "every aimed ray meets the part";
}

// A transform that flattens the part (the torus about y, its y scaled to 0: an annulus) cannot
// be inverted: the part is still picked on its flattened faces, and not in its hole.
TEST(Raycast, AFlattenedPartIsStillPicked) {
  const Scene s = one_part(glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 0.0, 1.0)), glm::dvec3(0.0));
  const Ray down{glm::dvec3(1.0, 5.0, 0.0), glm::dvec3(0.0, -1.0, 0.0)};  // onto the ring at x = 1
  const auto hit = raycast_part(s, 0, down);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 5.0, 1e-12);
  EXPECT_FALSE(raycast_part(s, 0, Ray{glm::dvec3(0.0, 5.0, 0.0), glm::dvec3(0.0, -1.0, 0.0)}));  // the hole
}

}  // namespace

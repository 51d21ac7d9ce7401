// Deterministic test meshes for the Wavemesh suites, the samples and the benchmark.
//
// Every generator is a pure function of its arguments: the random ones take an explicit seed
// and draw from std::mt19937 through integer arithmetic of their own (not the standard
// distributions, whose algorithms differ between standard libraries), so a given call gives
// the same mesh, bit for bit, everywhere.
//
// Orientation convention: triangles are counter-clockwise seen from outside (the normal
// (b - a) x (c - a) points out of closed surfaces, and +z for the open grid).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wavemesh/wavemesh.h"

namespace wavemesh_test {

// The regular icosahedron on the unit sphere followed by `levels` 1:4 subdivisions: each
// triangle (a, b, c) of level L becomes, at triangles 4i .. 4i+3 of level L+1,
//   (a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca)
// where xy is the vertex inserted on edge xy (one per edge, appended after the old
// vertices, pushed to the unit sphere). Old vertices keep their index and position, so level
// L is a prefix of level L+1. 10 * 4^L + 2 vertices, 20 * 4^L triangles. levels <= 10.
wavemesh::Mesh loopSubdividedIcosahedron(int levels);

// A closed torus (genus 1) of `rings` x `segments` vertices (both >= 3), each quad split
// into two triangles along a fixed diagonal. Major radius 1, minor radius 0.35, axis z.
wavemesh::Mesh torus(int rings, int segments);

// torus(rings, segments) with the triangles of a holeRings x holeSegments block of quads
// removed (a genus-1 surface with one boundary loop); vertices left unused are dropped and the
// others renumbered in order. 1 <= holeRings <= rings - 2, 1 <= holeSegments <= segments - 2.
wavemesh::Mesh torusWithHole(int rings, int segments, int holeRings, int holeSegments);

// A planar grid of (nx + 1) x (ny + 1) vertices over [0, nx] x [0, ny] (nx, ny >= 1), one
// boundary loop, each cell split into two triangles with alternating diagonals
// (checkerboard), z perturbed by noise in [-0.05, 0.05] drawn from `seed`.
wavemesh::Mesh openGrid(int nx, int ny, uint32_t seed = 1);

// Four disjoint closed components offset in space: subdivided icosahedra of 1, 2 and 3
// levels and a 12 x 8 torus. Components are contiguous in the vertex and triangle arrays.
wavemesh::Mesh severalComponents();

// A 1-level subdivided icosahedron (closed, 42 vertices) with
//  - one fin triangle on one of its edges (that edge has three triangles),
//  - two fin triangles on another edge (four triangles there),
//  - a second closed surface (an icosahedron) that touches it in one shared vertex
//    (a non-manifold "bowtie" vertex).
wavemesh::Mesh nonManifoldFin();
// The parts of nonManifoldFin() alone, to tell which one a codec trips on:
// the closed mesh with its three fins, and the two closed surfaces touching at a vertex.
wavemesh::Mesh nonManifoldEdgeOnly();
wavemesh::Mesh nonManifoldVertexOnly();

// `n` disconnected triangles with 3n distinct vertices at random positions.
wavemesh::Mesh triangleSoup(int n, uint32_t seed);

// A closed genus-0 irregular mesh with about `targetVertices` vertices (at least 12):
// an icosahedron refined by random 1:3 splits of random triangles, interleaved with random
// valid edge flips (no duplicate edge, valence >= 3, no fold of the surface; biased towards
// valence 6 so that valences stay varied but bounded, about 3..15), positions on a bumpy
// sphere of radius about 1. Linear time and memory (1M vertices in about 2 s, ~100 MB).
wavemesh::Mesh randomIrregular(uint32_t targetVertices, uint32_t seed);

// A closed 1-level subdivided icosahedron (42 vertices) plus, appended in this order:
//  - triangles with repeated indices: (0, 0, 1), (2, 3, 3), (4, 4, 4),
//  - a zero-area triangle on three distinct collinear vertices (new vertices),
//  - a zero-area triangle on three distinct vertices at the same position (new vertices),
//  - triangle 5 of the closed mesh once more (same orientation),
//  - triangle 7 of the closed mesh once more with the opposite orientation.
wavemesh::Mesh duplicateDegenerateMix();

// The meshes the round-trip suites run on: every generator above at small sizes, by name
// ([A-Za-z0-9_]+, usable in a test name).
std::vector<std::string> standardTestMeshNames();
// The mesh of one of those names; an unknown name gives an empty mesh.
wavemesh::Mesh standardTestMesh(const std::string& name);

// Appends `part` to `mesh` (its indices shifted past the vertices already in `mesh`), its
// positions scaled by `scale` then moved by (dx, dy, dz).
void appendMesh(wavemesh::Mesh* mesh, const wavemesh::Mesh& part, double scale = 1.0,
                double dx = 0.0, double dy = 0.0, double dz = 0.0);

}  // namespace wavemesh_test

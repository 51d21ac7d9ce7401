// The decoder: header, base mesh, then one refinement per level chunk, each decoded as soon
// as its bytes are complete. Every count and index is checked; errors latch.
#include <algorithm>
#include <string>

#include "attribute_values.h"
#include "base_mesh_coder.h"
#include "entropy.h"
#include "geometry_coder.h"
#include "mesh_topology.h"
#include "refinement.h"
#include "side_data.h"
#include "stream_format.h"
#include "stream_header.h"
#include "wavemesh/wavemesh.h"
#include "wedges.h"

namespace wavemesh {
namespace {

// Reads each refinement symbol from the stream (see refinement.h).
struct DecoderSymbols {
  RangeDecoder& rc;
  int regular(BitModel& m) { return rc.decode(m); }
  int split(BitModel& m, uint32_t, uint32_t) { return rc.decode(m); }
  void newVertex(uint32_t, int32_t) {}
  int centre(BitModel& m, const uint32_t*) { return rc.decode(m); }
  void newCentre(uint32_t, const uint32_t*) {}
  int diagonal(BitModel& m, uint32_t, uint32_t, uint32_t, uint32_t) { return rc.decode(m); }
  int flip(BitModel& m, const uint32_t*, int) { return rc.decode(m); }
  int side(BitModel& m, const uint32_t*) { return rc.decode(m); }
};

constexpr const char* kBadRefinement = "refinement exceeds the decoder limits or flips an edge that is not there";

Status corrupt(int level, const std::string& what) {
  return Status::Error(StatusCode::kCorrupt, "corrupt stream at level " + std::to_string(level) + ": " + what);
}

}  // namespace

struct StreamDecoder::State {
  std::vector<uint8_t> buffer;  // StreamDecoder: every byte fed so far
  Status error;
  bool haveHeader = false;
  StreamHeader header;
  size_t nextChunk = 0;  // offset of the next chunk to decode
  int levelsDecoded = 0;
  int maxLevels = -1;    // stop after this many levels (decode() of a coarse level); -1: all
  uint32_t maxVertices = 1u << 24, maxTriangles = 1u << 25;  // DecodeOptions
  Status tooLarge;       // set when the next level is beyond the limits (not a corrupt state)
  std::vector<uint32_t> triangles;
  Topology topology;  // of `triangles`: its twins (not after the last level; valence and
                      // vertexEdge not kept, see refineFaces)
  std::vector<int32_t> positions;
  SideData side;
  RefinementModels refinementModels;
  GeometryModels geometryModels;
  // Attributes (wedges.h): the wedges of every vertex decoded so far; each vertex's owner
  // (itself, or for a copy the vertex it is merged into at the last level).
  AttributeChannels channels;
  WedgeModels wedgeModels;
  WedgeTable wedges;
  std::vector<uint32_t> owner;
  size_t nextMerge = 0;  // side.mergeCopy[nextMerge..] are beyond `owner` yet
  uint64_t plainWedges = 0;  // without attributes: the wedges so far (no table is kept)
  std::vector<uint32_t> finalWedges;  // the last level's corners' wedges

  int levelCount() const { return haveHeader ? static_cast<int>(header.levels.size()) : 0; }
  bool wantsMore() const {
    return !haveHeader || (levelsDecoded < levelCount() && (maxLevels < 0 || levelsDecoded < maxLevels));
  }

  // Decodes what data[0, size) (the whole stream received so far) completes.
  Status advance(const uint8_t* data, size_t size) {
    if (!error.ok()) return error;
    if (!haveHeader) {
      size_t headerBytes = 0;
      Status s = parseHeader(data, size, &header, &headerBytes);
      if (s.code == StatusCode::kTruncated) return Status::Ok();  // wait for more bytes
      if (!s.ok()) return error = s;
      haveHeader = true;
      nextChunk = headerBytes;
      channels.build(header.attributes);
      wedgeModels.init(channels);
      wedges.channels = channels.channels;
    }
    while (wantsMore()) {
      if (!withinLimits(levelsDecoded)) return tooLarge;
      const uint64_t bytes = header.levels[levelsDecoded].chunkBytes;
      if (size - nextChunk < bytes) break;
      Status s = decodeChunk(levelsDecoded, data + nextChunk, static_cast<size_t>(bytes));
      if (!s.ok()) return error = s;
      nextChunk += static_cast<size_t>(bytes);
      ++levelsDecoded;
    }
    return Status::Ok();
  }

  // The owners of vertices 0 .. n - 1: each its own, but the side data's copies, their
  // merge targets. Grown level by level, so that nothing is allocated for vertices the
  // stream has not paid for.
  void extendOwners(uint32_t n) {
    uint32_t v = static_cast<uint32_t>(owner.size());
    owner.resize(std::max<size_t>(n, owner.size()));
    for (; v < owner.size(); ++v) owner[v] = v;
    for (; nextMerge < side.mergeCopy.size() && side.mergeCopy[nextMerge] < owner.size(); ++nextMerge)
      owner[side.mergeCopy[nextMerge]] = side.mergeTarget[nextMerge];
  }

  // Whether level k is within the caller's limits (checked before its chunk is decoded);
  // sets tooLarge if not.
  bool withinLimits(int k) {
    const LevelEntry& l = header.levels[k];
    const bool last = k + 1 == levelCount();
    const uint64_t vertices = std::max<uint64_t>({l.vertices, l.outputVertices, last ? header.fullVertices : 0});
    const uint64_t triangles = last ? header.fullTriangles : l.triangles;
    if (vertices <= maxVertices && triangles <= maxTriangles) return true;
    tooLarge = Status::Error(StatusCode::kTooLarge,
                             "level " + std::to_string(k) + " has " + std::to_string(vertices) + " vertices and " +
                                 std::to_string(triangles) + " triangles; the limits are " + std::to_string(maxVertices) +
                                 " and " + std::to_string(maxTriangles));
    return false;
  }

  // In the last chunk: the extra vertices and side triangles (kind 7, absent when there are
  // none), then the counts of the full mesh checked against the header (5.2).
  Status decodeSideTriangles(int k, const std::vector<SubStream>& parts) {
    if (k + 1 != levelCount()) return Status::Ok();
    const LevelEntry& last = header.levels.back();
    const uint32_t maxSide = header.fullTriangles - last.triangles;  // checked in chunk 0
    if (const SubStream* full = findSubStream(parts, kSideTriangles)) {
      SideData extra;
      if (!decodeSideData(full->data, full->size, last.vertices, maxSide, header.grid.bits, &extra) || !extra.mergeCopy.empty())
        return corrupt(k, "bad side triangles");
      side.extraPositions = std::move(extra.extraPositions);
      side.sideTriangles = std::move(extra.sideTriangles);
    }
    const uint64_t sideVertices = uint64_t{last.vertices} - side.mergeCopy.size() + side.extraPositions.size() / 3;
    for (uint32_t o : side.sideTriangles)
      if (o >= sideVertices) return corrupt(k, "a side triangle beyond the side numbering");
    const uint64_t outTriangles = uint64_t{last.triangles} + side.sideTriangles.size() / 3;
    if (sideVertices > header.fullVertices || outTriangles != header.fullTriangles)
      return corrupt(k, "side data does not match the header's counts");
    return Status::Ok();
  }

  Status decodeChunk(int k, const uint8_t* data, size_t size) {
    if (!chunkCheckOk(header.streamId, static_cast<uint32_t>(k), data, size))
      return corrupt(k, "the chunk's check does not match its bytes (damaged, or a chunk of another stream)");
    std::vector<SubStream> parts;
    if (!splitChunk(data, size - kCheckBytes, &parts)) return corrupt(k, "bad sub-stream framing");
    const SubStream* attributes = findSubStream(parts, kAttributes);
    if (!attributes && channels.channels > 0) return corrupt(k, "missing attribute sub-stream");
    RangeDecoder attributeCoder(attributes ? attributes->data : nullptr, attributes ? attributes->size : 0);
    const LevelEntry& entry = header.levels[k];
    const int bits = header.grid.bits;
    if (k == 0) {
      const SubStream* conn = findSubStream(parts, kBaseConnectivity);
      const SubStream* geom = findSubStream(parts, kBaseGeometry);
      const SubStream* sideData = findSubStream(parts, kSideData);
      if (!conn || !geom || !sideData) return corrupt(0, "missing base mesh sub-stream");
      if (!decodeBaseConnectivity(conn->data, conn->size, entry.vertices, entry.triangles, &triangles))
        return corrupt(0, "bad base mesh triangles");
      if (!decodeBaseGeometry(geom->data, geom->size, entry.vertices, bits, triangles, &positions))
        return corrupt(0, "bad base mesh positions");
      // The base mesh of a valid stream is manifold; a broken one only gives garbage, safely.
      if (header.levels.size() > 1) topology.build(triangles, entry.vertices, false);
      const LevelEntry& last = header.levels.back();
      if (header.fullTriangles < last.triangles) return corrupt(0, "fewer triangles in the full mesh than in its last level");
      // The merges; the extra vertices and side triangles come with the last chunk (5.1).
      if (!decodeSideData(sideData->data, sideData->size, last.vertices, 0, bits, &side) || !side.extraPositions.empty())
        return corrupt(0, "bad side data");
      if (uint64_t{last.vertices} - side.mergeCopy.size() > header.fullVertices)
        return corrupt(0, "side data does not match the header's counts");
      if (Status s = decodeSideTriangles(k, parts); !s.ok()) return s;
      extendOwners(entry.vertices);
      std::vector<Parents> parents;
      if (channels.channels > 0) baseVertexParents(baseCorners(triangles, entry.vertices), owner, &parents);
      NewVertexFaces faces;
      if (wantsNormals(channels)) faces.build(triangles, 0, entry.vertices);
      return decodeWedges(k, attributeCoder, 0, entry.vertices, parents, faces);
    }
    if (Status s = decodeSideTriangles(k, parts); !s.ok()) return s;
    const SubStream* connSub = findSubStream(parts, kRefinement);
    const SubStream* geomSub = findSubStream(parts, kResiduals);
    if (!connSub || !geomSub) return corrupt(k, "missing refinement sub-stream");
    const uint32_t coarseVertices = static_cast<uint32_t>(positions.size() / 3);
    extendOwners(entry.vertices);
    const Topology& topo = topology;
    RefinedLevel refined;
    RefinementProgress progress;
    RangeDecoder conn(connSub->data, connSub->size);
    DecoderSymbols symbols{conn};
    if (!refineVertices(triangles, topo, coarseVertices, positions, bits, refinementModels, symbols, &progress, &refined))
      return corrupt(k, kBadRefinement);
    if (coarseVertices + refined.splitEdge.size() + refined.centreFace.size() != entry.vertices ||
        progress.fineFaces != entry.triangles)
      return corrupt(k, "refinement does not match the level's counts");
    // The geometry's header says whether its predictions need the fine faces; if not, the
    // positions come first and the faces' decisions take contexts from them (refinement.h).
    RangeDecoder geom(geomSub->data, geomSub->size);
    const LevelGeometry level{triangles, topo, refined, refined.topology, bits};
    LevelGeometryHeader header;
    decodeLevelGeometryHeader(geom, geometryModels, level, positions, &header);
    const bool facesFirst = header.usesFineMesh();
    // After the last level to decode nothing reads the fine adjacency (refinement.h).
    const bool last = k + 1 == levelCount() || k + 1 == maxLevels;
    // The fine triangles of the attributes (8.3) read the twins at every level.
    const bool fineTriangles = wantsFineTriangles(channels);
    const FineAdjacency adjacency = facesFirst && header.usesParallelogram() ? FineAdjacency::kTwinsAndStars
                                    : last && !fineTriangles                   ? FineAdjacency::kNone
                                                                               : FineAdjacency::kTwins;
    if (facesFirst && !refineFaces(triangles, topo, refinementModels, symbols, progress, nullptr, adjacency, &refined))
      return corrupt(k, kBadRefinement);
    if (!decodeLevelGeometryValues(geom, geometryModels, level, header, &positions))
      return corrupt(k, "position outside the grid");
    // Freed before the faces are made, so that the level's peak memory is not the sum.
    header = LevelGeometryHeader();
    if (!facesFirst && !refineFaces(triangles, topo, refinementModels, symbols, progress, positions.data(), adjacency, &refined))
      return corrupt(k, kBadRefinement);
    // Without attributes a new vertex has one wedge and nothing coded: no parents needed.
    std::vector<Parents> parents;
    if (channels.channels > 0) newVertexParents(triangles, refined.splitEdge, refined.centreFace, owner, &parents);
    // The faces around the new vertices, for their normals and their fine triangles.
    NewVertexFaces faces;
    if (wantsNormals(channels) || fineTriangles) faces.build(refined.triangles, coarseVertices, entry.vertices - coarseVertices);
    if (fineTriangles) newVertexFineTriangles(refined.triangles, refined.topology.twin, faces, owner, &parents);
    triangles = std::move(refined.triangles);
    topology = std::move(refined.topology);
    topology.triangles = &triangles;
    return decodeWedges(k, attributeCoder, coarseVertices, entry.vertices - coarseVertices, parents, faces);
  }

  // The wedges of level k's `count` new vertices (from `firstNew`, with their parents if the
  // stream has attributes), and at the last level those of the extra vertices and every
  // corner's.
  Status decodeWedges(int k, RangeDecoder& rc, uint32_t firstNew, uint32_t count, const std::vector<Parents>& parents,
                      const NewVertexFaces& faces) {
    const bool last = k + 1 == levelCount();
    const uint64_t limit = last ? header.fullVertices : header.levels[k].outputVertices;
    if (channels.channels == 0) {  // one wedge per vertex that is its own owner: only counted
      for (uint32_t v = firstNew; v < firstNew + count; ++v) plainWedges += owner[v] == v;
    } else {
      const bool normals = wantsNormals(channels);  // then `faces` is built
      for (uint32_t i = 0; i < count; ++i) {
        const uint32_t v = firstNew + i;
        VertexGeometry g;
        if (normals) faces.geometry(triangles, positions.data(), i, &g);
        g.positions = positions.data();
        g.vertex = v;
        if (owner[v] != v) {
          addCopy(&wedges, v, owner[v]);
        } else if (!decodeVertexWedges(rc, wedgeModels, channels, &wedges, v, parents[i], g, limit)) {
          return corrupt(k, "bad attribute values");
        }
      }
    }
    if (!last) {
      if (wedgeCount() != limit) return corrupt(k, "the level's wedges do not match the header's vertex count");
      return Status::Ok();
    }
    const uint32_t decoded = static_cast<uint32_t>(owner.size());
    const uint32_t extras = static_cast<uint32_t>(side.extraPositions.size() / 3);
    if (channels.channels == 0) {  // one wedge per vertex, no corner coded
      plainWedges += extras;
      if (wedgeCount() != limit) return corrupt(k, "the wedges do not match the header's vertex count");
      if (side.mergeCopy.empty() && extras == 0 && side.sideTriangles.empty()) {
        finalWedges = std::move(triangles);  // each vertex is its own wedge; triangles is done with
      } else {
        const std::vector<uint32_t> wedgeOf = plainWedgeOf(extras);
        finalWedges = finalCorners(triangles, owner, extras, side.sideTriangles, &wedgeOf);
      }
      return Status::Ok();
    }
    for (uint32_t e = 0; e < extras; ++e)
      if (!decodeVertexWedges(rc, wedgeModels, channels, &wedges, decoded + e, Parents(), VertexGeometry(), limit))
        return corrupt(k, "bad attribute values of the side data's vertices");
    if (wedgeCount() != limit) return corrupt(k, "the wedges do not match the header's vertex count");
    const std::vector<uint32_t> corners = finalCorners(triangles, owner, extras, side.sideTriangles);
    if (!decodeCornerWedges(rc, wedgeModels, channels, wedges, corners, &finalWedges))
      return corrupt(k, "bad corner wedges");
    return Status::Ok();
  }

  uint64_t wedgeCount() const { return channels.channels == 0 ? plainWedges : wedges.wedges(); }

  // Without attributes: the wedge of each decoded vertex (its owner's; the owners numbered in
  // order), then of the `extras` extra vertices. What WedgeTable::first would hold.
  std::vector<uint32_t> plainWedgeOf(uint32_t extras) const {
    std::vector<uint32_t> wedgeOf(owner.size() + extras);
    uint32_t next = 0;
    for (size_t v = 0; v < owner.size(); ++v) wedgeOf[v] = owner[v] == v ? next++ : wedgeOf[owner[v]];
    for (uint32_t e = 0; e < extras; ++e) wedgeOf[owner.size() + e] = next++;
    return wedgeOf;
  }

  // The current mesh: one vertex per wedge, each corner at the wedge it uses. `take` moves
  // the state's buffers out (the state is finished with).
  Status mesh(DecodedMesh* out, bool take = false) {
    if (!error.ok()) return error;  // the state may hold a half-decoded level
    if (levelsDecoded == 0) return Status::Error(StatusCode::kTruncated, "no level of the stream is complete yet");
    const bool complete = levelsDecoded == levelCount();
    out->level = levelsDecoded - 1;
    out->level_count = levelCount();
    const bool plain = channels.channels == 0;
    if (complete) {
      out->mesh.indices = take ? std::move(finalWedges) : finalWedges;
    } else if (plain) {
      const std::vector<uint32_t> wedgeOf = plainWedgeOf(0);
      out->mesh.indices.resize(triangles.size());
      for (size_t i = 0; i < triangles.size(); ++i) out->mesh.indices[i] = wedgeOf[triangles[i]];
    } else {
      std::vector<uint32_t> corners(triangles.size());
      for (size_t i = 0; i < triangles.size(); ++i) corners[i] = owner[triangles[i]];
      coarseCornerWedges(channels, wedges, corners, &out->mesh.indices);
    }
    const uint32_t count = static_cast<uint32_t>(wedgeCount());
    const uint32_t decoded = static_cast<uint32_t>(positions.size() / 3);
    out->mesh.positions.resize(size_t{count} * 3);
    out->grid_positions.resize(size_t{count} * 3);
    // The vertex of each wedge: the table's, or without attributes each owner in order, then
    // the extra vertices.
    uint32_t nextVertex = 0;
    for (uint32_t w = 0; w < count; ++w) {
      uint32_t v;
      if (!plain) {
        v = wedges.owner[w];
      } else {
        while (nextVertex < owner.size() && owner[nextVertex] != nextVertex) ++nextVertex;
        v = nextVertex++;
      }
      const int32_t* p = v < decoded ? &positions[3 * size_t{v}] : &side.extraPositions[3 * size_t{v - decoded}];
      for (int ax = 0; ax < 3; ++ax) {
        out->grid_positions[3 * size_t{w} + ax] = static_cast<uint32_t>(p[ax]);
        out->mesh.positions[3 * size_t{w} + ax] = dequantize(header.grid, ax, static_cast<uint32_t>(p[ax]));
      }
    }
    out->mesh.attributes.clear();
    for (size_t a = 0; a < channels.layouts.size(); ++a) {
      VertexAttribute attribute = channels.layouts[a].desc;
      dequantizeAttribute(channels.layouts[a], wedges.values.data(), count, channels.channels, channels.first[a],
                          &attribute.data);
      out->mesh.attributes.push_back(std::move(attribute));
    }
    return Status::Ok();
  }
};

StreamDecoder::StreamDecoder() : state_(new State) {}
StreamDecoder::StreamDecoder(const DecodeOptions& options) : state_(new State) {
  state_->maxVertices = options.max_vertices;
  state_->maxTriangles = options.max_triangles;
}
StreamDecoder::~StreamDecoder() = default;

Status StreamDecoder::feed(const uint8_t* data, size_t size) {
  if (!state_->error.ok()) return state_->error;
  if (!state_->tooLarge.ok()) return state_->tooLarge;
  state_->buffer.insert(state_->buffer.end(), data, data + size);
  return state_->advance(state_->buffer.data(), state_->buffer.size());
}
int StreamDecoder::levelsDecoded() const { return state_->levelsDecoded; }
int StreamDecoder::levelCount() const { return state_->levelCount(); }
bool StreamDecoder::complete() const { return state_->haveHeader && state_->levelsDecoded == state_->levelCount(); }
Status StreamDecoder::currentMesh(DecodedMesh* out) const { return state_->mesh(out); }

Status decode(const uint8_t* data, size_t size, DecodedMesh* out, int level) {
  DecodeOptions options;
  options.level = level;
  return decode(data, size, out, options);
}

Status decode(const uint8_t* data, size_t size, DecodedMesh* out, const DecodeOptions& options) {
  StreamDecoder::State state;
  const int level = options.level;
  state.maxLevels = level < 0 || level >= static_cast<int>(kMaxLevels) ? -1 : level + 1;
  state.maxVertices = options.max_vertices;
  state.maxTriangles = options.max_triangles;
  Status s = state.advance(data, size);
  if (!s.ok()) return s;

  if (!state.haveHeader) return Status::Error(StatusCode::kTruncated, "stream ends inside its header");
  if (state.levelsDecoded == 0) return Status::Error(StatusCode::kTruncated, "stream ends inside its base mesh");
  if (state.levelsDecoded == state.levelCount() && state.nextChunk != size)
    return Status::Error(StatusCode::kTrailingBytes,
                         std::to_string(size - state.nextChunk) + " bytes after the end of the stream");
  return state.mesh(out, true);
}

Status readInfo(const uint8_t* data, size_t size, StreamInfo* info) {
  StreamHeader header;
  size_t offset = 0;
  Status s = parseHeader(data, size, &header, &offset);
  if (!s.ok()) return s;
  *info = StreamInfo();
  info->version = kVersion;
  info->position_bits = header.grid.bits;
  for (int a = 0; a < 3; ++a) info->origin[a] = header.grid.origin[a];
  info->step = header.grid.step;
  info->vertices = header.fullVertices;
  info->triangles = header.fullTriangles;
  info->bytes = offset;
  for (const LevelEntry& l : header.levels) info->bytes += l.chunkBytes;
  for (const AttributeLayout& a : header.attributes) info->attributes.push_back(a.desc);
  BitModel regularModel;  // the regular flag is each refinement's first symbol, with its own model
  for (size_t k = 0; k < header.levels.size(); ++k) {
    const LevelEntry& l = header.levels[k];
    if (size - offset < l.chunkBytes) break;
    const size_t chunkBytes = static_cast<size_t>(l.chunkBytes);
    if (!chunkCheckOk(header.streamId, static_cast<uint32_t>(k), data + offset, chunkBytes))
      return corrupt(static_cast<int>(k), "the chunk's check does not match its bytes");
    std::vector<SubStream> parts;
    if (!splitChunk(data + offset, chunkBytes - kCheckBytes, &parts))
      return corrupt(static_cast<int>(k), "bad sub-stream framing");
    LevelInfo li;
    // The last level is the lossless mesh: its counts are after the side data.
    const bool last = k + 1 == header.levels.size();
    li.vertices = last ? header.fullVertices : l.outputVertices;
    li.triangles = last ? header.fullTriangles : l.triangles;
    li.bytes = l.chunkBytes + (k == 0 ? offset : 0);
    for (const SubStream& p : parts) {
      if (p.kind == kBaseConnectivity || p.kind == kSideData || p.kind == kSideTriangles || p.kind == kRefinement)
        li.connectivity_bits += 8 * p.size;
      if (p.kind == kBaseGeometry || p.kind == kResiduals) li.geometry_bits += 8 * p.size;
      if (p.kind == kAttributes) li.attribute_bits += 8 * p.size;
    }
    if (const SubStream* r = k > 0 ? findSubStream(parts, kRefinement) : nullptr) {  // as the decoder does
      RangeDecoder rc(r->data, r->size);
      li.regular = rc.decode(regularModel) != 0;
    }
    info->levels.push_back(li);
    offset += static_cast<size_t>(l.chunkBytes);
  }
  return Status::Ok();
}

}  // namespace wavemesh

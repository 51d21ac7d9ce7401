#include "draco_codec.h"

#include <algorithm>
#include <cmath>

#include "draco/compression/decode.h"
#include "draco/compression/encode.h"

namespace wmbench {

const char* const kDracoSkipped = "draco skipped: non-finite coordinates";

bool dracoCanEncode(const CompactMesh& mesh) {
  return std::all_of(mesh.positions.begin(), mesh.positions.end(),
                     [](float x) { return std::isfinite(x); });
}

std::unique_ptr<draco::Mesh> toDraco(const CompactMesh& mesh) {
  auto out = std::make_unique<draco::Mesh>();
  const size_t n = mesh.vertexCount();
  out->set_num_points(static_cast<uint32_t>(n));
  draco::GeometryAttribute position;
  position.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
                sizeof(float) * 3, 0);
  const int id = out->AddAttribute(position, true, static_cast<uint32_t>(n));
  draco::PointAttribute* attribute = out->attribute(id);
  for (size_t i = 0; i < n; ++i) {
    attribute->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)),
                                 &mesh.positions[3 * i]);
  }
  const size_t t = mesh.triangleCount();
  out->SetNumFaces(t);
  for (size_t i = 0; i < t; ++i) {
    const uint32_t* f = &mesh.indices[3 * i];
    out->SetFace(draco::FaceIndex(static_cast<uint32_t>(i)),
                 {{draco::PointIndex(f[0]), draco::PointIndex(f[1]), draco::PointIndex(f[2])}});
  }
  return out;
}

namespace {

void configure(draco::Encoder* encoder, int bits, int level) {
  encoder->SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  encoder->SetSpeedOptions(10 - level, 10 - level);
}

}  // namespace

DracoFigures runDraco(const draco::Mesh& mesh, size_t vertices, int bits, int level, int runs) {
  DracoFigures f;
  std::vector<char> stream;
  std::vector<double> times;
  for (int r = 0; r < runs; ++r) {
    draco::Encoder encoder;
    configure(&encoder, bits, level);
    draco::EncoderBuffer buffer;
    const Clock::time_point start = Clock::now();
    const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
    times.push_back(msSince(start));
    if (!status.ok()) {
      f.error = "draco encode: " + status.error_msg_string();
      return f;
    }
    if (r + 1 == runs) stream.assign(buffer.data(), buffer.data() + buffer.size());
  }
  f.encode_ms = median(times);
  f.bytes = stream.size();
  f.bpv = vertices ? 8.0 * static_cast<double>(f.bytes) / static_cast<double>(vertices) : kNaN;
  times.clear();
  for (int r = 0; r < runs; ++r) {
    draco::DecoderBuffer buffer;
    buffer.Init(stream.data(), stream.size());
    draco::Decoder decoder;
    const Clock::time_point start = Clock::now();
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    times.push_back(msSince(start));
    if (!decoded.ok()) {
      f.error = "draco decode: " + decoded.status().error_msg_string();
      return f;
    }
    f.decoded_faces = decoded.value()->num_faces();
  }
  f.decode_ms = median(times);
  f.ok = true;
  return f;
}

DracoRoundTrip dracoRoundTrip(const CompactMesh& mesh, int bits, int level) {
  DracoRoundTrip r;
  const std::unique_ptr<draco::Mesh> in = toDraco(mesh);
  draco::Encoder encoder;
  configure(&encoder, bits, level);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(*in, &buffer);
  if (!status.ok()) {
    r.error = "draco encode: " + status.error_msg_string();
    return r;
  }
  draco::DecoderBuffer input;
  input.Init(buffer.data(), buffer.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&input);
  if (!decoded.ok()) {
    r.error = "draco decode: " + decoded.status().error_msg_string();
    return r;
  }
  const draco::Mesh& out = *decoded.value();
  const draco::PointAttribute* position = out.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!position) {
    r.error = "draco decode: no position attribute";
    return r;
  }
  r.positions.resize(3 * size_t{out.num_points()});
  for (uint32_t i = 0; i < out.num_points(); ++i) {
    position->ConvertValue<float, 3>(position->mapped_index(draco::PointIndex(i)),
                                     &r.positions[3 * size_t{i}]);
  }
  r.indices.reserve(3 * size_t{out.num_faces()});
  for (uint32_t f = 0; f < out.num_faces(); ++f) {
    const draco::Mesh::Face& face = out.face(draco::FaceIndex(f));
    for (int k = 0; k < 3; ++k) r.indices.push_back(face[k].value());
  }
  r.bytes = buffer.size();
  r.ok = true;
  return r;
}

}  // namespace wmbench

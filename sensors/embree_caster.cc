#include "sensors/embree_caster.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "core/parallel.h"

namespace lagr::sensors {
namespace {

constexpr size_t kBlock = 1024;  // rays per work item; a multiple of the packet size
constexpr int kPacket = 16;
constexpr uint32_t kPairBit = 0x80000000u;  // the quad holds two triangles

const char* ErrorName(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN:
      return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION:
      return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED:
      return "RTC_ERROR_CANCELLED";
  }
  return "unknown Embree error code";
}

}  // namespace

struct EmbreeCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::array<float, 3>> normals;
  std::vector<std::array<uint32_t, 4>> quads;  // while building
  std::vector<uint32_t> quad_tri;              // quad -> first triangle | kPairBit
  bool use_quads = false;
  std::mutex mu;
  std::string last_message;

  static void OnError(void* user, RTCError code, const char* str) {
    auto* self = static_cast<Impl*>(user);
    std::lock_guard<std::mutex> lock(self->mu);
    self->last_message = std::string(ErrorName(code)) + ": " + (str ? str : "");
  }

  // Throws when the calling thread has a pending error on the device.
  void Check(const char* what) {
    const RTCError e = rtcGetDeviceError(device);
    if (e == RTC_ERROR_NONE) return;
    std::string msg;
    {
      std::lock_guard<std::mutex> lock(mu);
      msg = last_message.empty() ? ErrorName(e) : last_message;
    }
    throw EmbreeError(std::string("Embree error in ") + what + ": " + msg);
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

EmbreeCaster::EmbreeCaster(const scenes::Mesh& mesh, const EmbreeCasterOptions& opt)
    : mesh_(mesh), impl_(std::make_unique<Impl>()) {
  api_ = opt.api;
  if (mesh.TriangleCount() >= kPairBit) throw EmbreeError("EmbreeCaster: too many triangles");
  threads_ = core::ResolveThreads(opt.threads);
  // Refuse what Embree would silently drop or misread.
  if (mesh.TriangleCount() == 0) throw EmbreeError("EmbreeCaster: the mesh has no triangles");
  if (mesh.VertexCount() >= 0xffffffffu) throw EmbreeError("EmbreeCaster: too many vertices");
  for (size_t v = 0; v < mesh.VertexCount(); ++v)
    for (float c : mesh.vertices[v])
      if (!std::isfinite(c))
        throw EmbreeError("EmbreeCaster: vertex " + std::to_string(v) + " is not finite");
  for (size_t t = 0; t < mesh.TriangleCount(); ++t)
    for (uint32_t v : mesh.triangles[t])
      if (v >= mesh.VertexCount())
        throw EmbreeError("EmbreeCaster: triangle " + std::to_string(t) + " refers to vertex " +
                          std::to_string(v) + " of " + std::to_string(mesh.VertexCount()));

  Impl& I = *impl_;
  I.device = rtcNewDevice(opt.device_config.empty() ? nullptr : opt.device_config.c_str());
  if (!I.device)
    throw EmbreeError(std::string("Embree error in rtcNewDevice(\"") + opt.device_config +
                      "\"): " + ErrorName(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(I.device, &Impl::OnError, &I);
  I.Check("rtcSetDeviceErrorFunction");

  I.scene = rtcNewScene(I.device);
  I.Check("rtcNewScene");
  rtcSetSceneFlags(I.scene, opt.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(I.scene,
                          opt.high_quality ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
  I.Check("rtcSetSceneFlags");

  // Quads: neighbouring triangles (a, b, c), (a, c, d) of the mesh (every ground cell, every
  // band of a capsule or ellipsoid) become one Embree quad (b, c, d, a), whose two triangles
  // (v0, v1, v3) and (v2, v3, v1) are exactly those two: half the primitives, a faster BVH. A
  // triangle without such a partner is a quad with v3 = v2. Hits map back to the triangle.
  if (opt.quads) {
    const auto& T = mesh.triangles;
    for (uint32_t t = 0; t < T.size();) {
      const bool pair = t + 1 < T.size() && T[t + 1][0] == T[t][0] && T[t + 1][1] == T[t][2];
      I.quads.push_back(pair ? std::array<uint32_t, 4>{T[t][1], T[t][2], T[t + 1][2], T[t][0]}
                             : std::array<uint32_t, 4>{T[t][0], T[t][1], T[t][2], T[t][2]});
      I.quad_tri.push_back(pair ? t | kPairBit : t);
      t += pair ? 2 : 1;
    }
  }
  RTCGeometry geom =
      rtcNewGeometry(I.device, opt.quads ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
  I.Check("rtcNewGeometry");
  // Embree allocates (and pads) the buffers; the mesh is copied into them.
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.VertexCount()));
  const size_t nprim = opt.quads ? I.quads.size() : mesh.TriangleCount();
  const int per = opt.quads ? 4 : 3;
  auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, opt.quads ? RTC_FORMAT_UINT4 : RTC_FORMAT_UINT3,
      per * sizeof(uint32_t), nprim));
  if (!vb || !ib) {
    rtcReleaseGeometry(geom);
    I.Check("rtcSetNewGeometryBuffer");
    throw EmbreeError("Embree error in rtcSetNewGeometryBuffer: no buffer returned");
  }
  std::copy(mesh.vertices.front().data(), mesh.vertices.front().data() + 3 * mesh.VertexCount(),
            vb);
  if (opt.quads)
    std::copy(I.quads.front().data(), I.quads.front().data() + 4 * nprim, ib);
  else
    std::copy(mesh.triangles.front().data(), mesh.triangles.front().data() + 3 * nprim, ib);
  I.quads.clear();
  I.quads.shrink_to_fit();
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(I.scene, geom, 0);
  rtcReleaseGeometry(geom);
  I.Check("rtcCommitGeometry");
  rtcCommitScene(I.scene);
  I.Check("rtcCommitScene");

  // The built scene must span the mesh: a BVH that lost geometry would make rays miss silently.
  RTCBounds b;
  rtcGetSceneBounds(I.scene, &b);
  I.Check("rtcGetSceneBounds");
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (const auto& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
  const float blo[3] = {b.lower_x, b.lower_y, b.lower_z},
              bhi[3] = {b.upper_x, b.upper_y, b.upper_z};
  for (int k = 0; k < 3; ++k) {
    const float tol = 1e-4f * (1 + std::abs(lo[k]) + std::abs(hi[k]));
    if (!(std::abs(blo[k] - lo[k]) <= tol && std::abs(bhi[k] - hi[k]) <= tol))
      throw EmbreeError("EmbreeCaster: Embree's scene bounds do not match the mesh's (axis " +
                        std::to_string(k) + ")");
  }
  I.normals = TriangleNormals(mesh);
  I.use_quads = opt.quads;
}

EmbreeCaster::~EmbreeCaster() = default;

void EmbreeCaster::Cast(std::span<const Ray> rays, std::span<Hit> hits) const {
  if (rays.size() != hits.size())
    throw std::invalid_argument("EmbreeCaster::Cast: rays and hits differ in size");
  const size_t n = rays.size();
  const size_t blocks = (n + kBlock - 1) / kBlock;
  Impl& I = *impl_;

  // Embree needs 0 <= tnear <= tfar; an empty interval is simply not cast.
  auto interval = [](const Ray& r, float* tnear, float* tfar) {
    *tnear = std::max(r.tmin, 0.0f);
    *tfar = r.tmax;
    return *tnear <= *tfar;
  };
  auto store = [&](size_t i, bool valid, unsigned geom, unsigned prim, float tfar, float u,
                   float v) {
    Hit& h = hits[i];
    if (!valid || geom == RTC_INVALID_GEOMETRY_ID) {
      h = Hit{};
      return;
    }
    h.t = tfar;
    if (I.use_quads) {
      // Quad (u, v): the first triangle (v0, v1, v3) where u + v <= 1.
      const uint32_t q = I.quad_tri[prim];
      h.tri = (q & ~kPairBit) + ((q & kPairBit) && u + v > 1.0f ? 1 : 0);
    } else {
      h.tri = prim;
    }
    h.ng = I.normals[h.tri];
  };
  auto packets = [&](auto& rh, auto intersect, int width, size_t begin, size_t end) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) int valid[kPacket];
    for (size_t p0 = begin; p0 < end; p0 += width) {
      const int m = static_cast<int>(std::min<size_t>(width, end - p0));
      for (int k = 0; k < width; ++k) {
        const Ray& r = rays[p0 + std::min(k, m - 1)];
        float tnear = 0, tfar = 0;
        const bool ok = interval(r, &tnear, &tfar);
        valid[k] = k < m && ok ? -1 : 0;
        rh.ray.org_x[k] = r.org[0], rh.ray.org_y[k] = r.org[1], rh.ray.org_z[k] = r.org[2];
        rh.ray.dir_x[k] = r.dir[0], rh.ray.dir_y[k] = r.dir[1], rh.ray.dir_z[k] = r.dir[2];
        rh.ray.tnear[k] = tnear, rh.ray.tfar[k] = valid[k] ? tfar : tnear;
        rh.ray.time[k] = 0, rh.ray.mask[k] = 0xffffffffu, rh.ray.id[k] = static_cast<unsigned>(k);
        rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.primID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      intersect(valid, I.scene, &ctx, &rh);
      for (int k = 0; k < m; ++k)
        store(p0 + k, valid[k] != 0, rh.hit.geomID[k], rh.hit.primID[k], rh.ray.tfar[k],
              rh.hit.u[k], rh.hit.v[k]);
    }
  };
  auto fill1 = [&](RTCRayHit& rh, const Ray& r, bool* valid) {
    float tnear = 0, tfar = 0;
    *valid = interval(r, &tnear, &tfar);
    rh.ray.org_x = r.org[0], rh.ray.org_y = r.org[1], rh.ray.org_z = r.org[2];
    rh.ray.dir_x = r.dir[0], rh.ray.dir_y = r.dir[1], rh.ray.dir_z = r.dir[2];
    // An invalid ray gets an empty interval at tnear (tfar < tnear would trip Embree's checks).
    rh.ray.tnear = tnear, rh.ray.tfar = *valid ? tfar : tnear;
    rh.ray.time = 0, rh.ray.mask = *valid ? 0xffffffffu : 0u, rh.ray.id = 0, rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID, rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  };

  auto run_block = [&](size_t blk) {
    const size_t begin = blk * kBlock, end = std::min(n, (blk + 1) * kBlock);
    switch (api_) {
      case EmbreeApi::kPacket16: {
        alignas(64) RTCRayHit16 rh;
        packets(
            rh,
            [](const int* v, RTCScene s, RTCIntersectContext* c, RTCRayHit16* r) {
              rtcIntersect16(v, s, c, r);
            },
            16, begin, end);
        break;
      }
      case EmbreeApi::kPacket8: {
        alignas(32) RTCRayHit8 rh;
        packets(
            rh,
            [](const int* v, RTCScene s, RTCIntersectContext* c, RTCRayHit8* r) {
              rtcIntersect8(v, s, c, r);
            },
            8, begin, end);
        break;
      }
      case EmbreeApi::kSingle: {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh;
        for (size_t i = begin; i < end; ++i) {
          bool valid;
          fill1(rh, rays[i], &valid);
          if (valid) rtcIntersect1(I.scene, &ctx, &rh);
          store(i, valid, rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v);
        }
        break;
      }
      case EmbreeApi::kStream: {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        std::vector<RTCRayHit> rh(end - begin);
        std::vector<char> valid(end - begin);
        for (size_t i = begin; i < end; ++i) {
          bool v;
          fill1(rh[i - begin], rays[i], &v);
          valid[i - begin] = v;
        }
        rtcIntersect1M(I.scene, &ctx, rh.data(), static_cast<unsigned>(rh.size()),
                       sizeof(RTCRayHit));
        for (size_t i = begin; i < end; ++i) {
          const RTCRayHit& h = rh[i - begin];
          store(i, valid[i - begin] != 0, h.hit.geomID, h.hit.primID, h.ray.tfar, h.hit.u, h.hit.v);
        }
        break;
      }
    }
    I.Check("rtcIntersect");
  };

  // Blocks are independent (each writes only its own hits): the result does not depend on the
  // thread count; a failing block's error is rethrown as a sequential run would.
  core::ParallelFor(static_cast<int64_t>(blocks), threads_,
                    [&](int64_t b, int) { run_block(static_cast<size_t>(b)); });
}

}  // namespace lagr::sensors

// BVH build time and tree quality of every `--bvh-quality`, against Embree 3's build qualities on
// the same triangles in the same run (where Debian's libembree-dev is installed): a torus knot of
// `--triangles` triangles (1M by default, bench_mesh.json's mesh), `--runs` builds of each,
// interleaved, medians and minima in ms, and the SAH cost of our trees (traversal 1, triangle 1).
//   bench_bvh_build [--triangles N] [--runs R] [--threads T] [--quality Q...] [--no-peers]
#include <CLI/CLI.hpp>

#ifdef VKMARCH_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

#include <cstdio>
#include <string>
#include <vector>

#include "bench_support.h"
#include "core/threads.h"
#include "core/timer.h"
#include "mesh/bvh.h"
#include "mesh/bvh_wide.h"
#include "mesh/mesh_generator.h"

namespace {

using namespace vkm;

#ifdef VKMARCH_HAVE_EMBREE
// One rtcCommitScene over the mesh's triangles at `quality`, in ms (the geometry set up outside).
double embreeBuild(RTCDevice device, const TriangleMesh& mesh, RTCBuildQuality quality) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneBuildQuality(scene, quality);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions.data(), 0,
                             sizeof(glm::vec3), mesh.positions.size());
  rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.triangles.data(), 0,
                             sizeof(glm::uvec3), mesh.triangles.size());
  rtcSetGeometryBuildQuality(geom, quality);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  Stopwatch watch;
  rtcCommitScene(scene);
  double ms = watch.ms();
  rtcReleaseScene(scene);
  return ms;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"BVH build time and quality against Embree"};
  uint64_t triangles = 1000000;
  unsigned runs = 7, threads = 0;
  std::vector<std::string> qualities{"fast", "balanced", "high"};
  bool peers = true;
  app.add_option("--triangles", triangles, "torus knot triangles")->check(CLI::Range(uint64_t(100), uint64_t(1) << 26));
  app.add_option("--runs", runs, "builds of each")->check(CLI::Range(1u, 1000u));
  app.add_option("--threads", threads, "build threads (0: the machine's cores)")->check(CLI::Range(0u, 256u));
  app.add_option("--quality", qualities, "vkmarch's qualities to build")->check(CLI::IsMember({"fast", "balanced", "high"}));
  app.add_flag("!--no-peers", peers, "build no Embree trees");
  CLI11_PARSE(app, argc, argv);
  setThreadCount(threads);
  threads = threadCount();
  TriangleMesh mesh = torusKnot(triangles);
  std::vector<Aabb> boxes = triangleBoxes(mesh.positions, mesh.triangles);
  std::printf("%zu triangles, %u threads, %u runs each, interleaved\n", mesh.triangles.size(), threads, runs);

  struct Row {
    std::string name;
    std::vector<double> ms;
    double sah = 0;
  };
  std::vector<Row> rows;
  std::vector<std::pair<std::string, BvhQuality>> ours;
  for (const std::string& q : qualities)
    ours.push_back({"vkmarch " + q, q == "fast" ? BvhQuality::Fast : q == "high" ? BvhQuality::High : BvhQuality::Balanced});
  // Each quality binary, then collapsed to 4 wide (the default bottom level: build + collapse).
  for (const auto& [name, q] : ours) rows.push_back({name, {}, 0});
  for (const auto& [name, q] : ours) rows.push_back({name + ", 4-wide", {}, 0});
#ifdef VKMARCH_HAVE_EMBREE
  RTCDevice device = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
  const std::pair<const char*, RTCBuildQuality> theirs[] = {{"Embree LOW", RTC_BUILD_QUALITY_LOW},
                                                            {"Embree MEDIUM", RTC_BUILD_QUALITY_MEDIUM},
                                                            {"Embree HIGH", RTC_BUILD_QUALITY_HIGH}};
  if (peers)
    for (const auto& [name, q] : theirs) rows.push_back({name, {}, 0});
#endif
  for (unsigned r = 0; r < runs; ++r) {
    for (size_t i = 0; i < ours.size(); ++i) {
      Bvh bvh = buildBvh(boxes, {.quality = ours[i].second, .threads = threads});
      rows[i].ms.push_back(bvh.buildMs);
      rows[i].sah = sahCost(bvh);
      Stopwatch collapse;
      WideBvh wide = collapseToWide(bvh);
      rows[ours.size() + i].ms.push_back(bvh.buildMs + collapse.ms());
      if (wide.nodes.empty()) std::abort();
    }
#ifdef VKMARCH_HAVE_EMBREE
    for (size_t i = 0; peers && i < std::size(theirs); ++i)
      rows[2 * ours.size() + i].ms.push_back(embreeBuild(device, mesh, theirs[i].second));
#endif
  }
  std::printf("%-26s %10s %10s %10s\n", "build", "median ms", "min ms", "SAH cost");
  for (const Row& row : rows) {
    std::printf("%-26s %10.1f %10.1f ", row.name.c_str(), bench::median(row.ms), bench::minimum(row.ms));
    if (row.sah > 0) std::printf("%10.1f\n", row.sah); else std::printf("%10s\n", "-");
  }
#ifdef VKMARCH_HAVE_EMBREE
  rtcReleaseDevice(device);
#else
  std::printf("(Embree 3 not found at build time: no peer rows; apt install libembree-dev)\n");
#endif
  return 0;
}

// Per-frame cost of the writers, piece by piece, on one posed frame of a
// character: vertex normals, OBJ text (ObjWriter::format), glb bytes
// (GlbSequenceWriter::format), and writing each to a file (write_file_atomic).
// Rounds interleave the pieces; min and median over the rounds, thread CPU
// time besides wall clock, and MB/s of the bytes produced.
// Usage: volskin_bench_writers CHARACTER.glb OUT_DIR [ROUNDS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bench_util.h"
#include "core/file_util.h"
#include "mesh/normals.h"
#include "output/glb_sequence.h"
#include "formats/obj/obj_writer.h"
#include "volskin/frame_evaluator.h"
#include "volskin/gltf.h"

using namespace volskin;

namespace {

struct Piece {
  std::string name;
  std::function<size_t()> run;  // returns the bytes produced
  std::vector<double> wall, cpu;
  size_t bytes = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CHARACTER.glb OUT_DIR [ROUNDS]\n", argv[0]);
    return 2;
  }
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 20;
  const Character ch = load_character(argv[1]);
  const Topology topo = build_topology(ch);
  FrameEvaluator eval(ch, topo, nullptr);
  FrameRow row;
  const Clip* clip = ch.clips.empty() ? nullptr : &ch.clips[0];
  eval.evaluate(clip, clip ? 0.5 * (clip->start + clip->end) : 0, row);
  const std::vector<double> pos = eval.positions();
  std::vector<double> normals(pos.size()), scratch;
  compute_vertex_normals(topo, ch.triangles.data(), ch.triangle_count(), pos.data(), scratch, normals.data());
  std::filesystem::create_directories(argv[2]);
  const std::string obj_path = std::string(argv[2]) + "/frame.obj", glb_path = std::string(argv[2]) + "/frame.glb";

  const ObjWriter obj(ch);
  const GlbSequenceWriter glb(ch);
  std::string obj_buf, glb_buf;
  std::vector<Piece> pieces;
  pieces.push_back({"normals", [&] {
                      compute_vertex_normals(topo, ch.triangles.data(), ch.triangle_count(), pos.data(), scratch,
                                             normals.data());
                      return size_t(0);
                    }});
  pieces.push_back({"obj format", [&] {
                      obj.format(pos.data(), normals.data(), "# frame\n", obj_buf);
                      return obj_buf.size();
                    }});
  pieces.push_back({"obj write", [&] {
                      write_file_atomic(obj_path, obj_buf);
                      return obj_buf.size();
                    }});
  pieces.push_back({"glb format", [&] {
                      glb.format(pos.data(), normals.data(), glb_buf);
                      return glb_buf.size();
                    }});
  pieces.push_back({"glb write", [&] {
                      write_file_atomic(glb_path, glb_buf);
                      return glb_buf.size();
                    }});
  for (int r = 0; r < rounds; ++r)
    for (Piece& p : pieces) {
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = bench::thread_cpu_seconds();
      p.bytes = p.run();
      p.cpu.push_back(bench::thread_cpu_seconds() - c0);
      p.wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
    }
  std::printf("%s: %u vertices, %u triangles, %d rounds\n", argv[1], ch.vertex_count(), ch.triangle_count(), rounds);
  for (const Piece& p : pieces) {
    std::printf("  %-11s min %8.3f ms  median %8.3f ms  cpu min %8.3f ms", p.name.c_str(), 1e3 * bench::min_of(p.wall),
                1e3 * bench::median_of(p.wall), 1e3 * bench::min_of(p.cpu));
    if (p.bytes)
      std::printf("  %9zu bytes  %6.0f MB/s (min; cpu %.0f MB/s)", p.bytes, 1e-6 * double(p.bytes) / bench::min_of(p.wall),
                  1e-6 * double(p.bytes) / bench::min_of(p.cpu));
    std::printf("\n");
  }
  return 0;
}

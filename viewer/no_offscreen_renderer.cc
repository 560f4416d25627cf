// The viewer's OffscreenRenderer: refuses, instead of the OSMesa one (sim/offscreen_renderer.cc).
//
// The scenario runners the viewer drives (RunTrial, RunDoorTrial) can also render key frames
// offscreen, so s4c::sim's static library would pull the OSMesa renderer into this program, and
// libOSMesa would load next to the window's libGL: both export the GL entry points MuJoCo
// looks up, and MuJoCo may pick OSMesa's, which draw nothing without an OSMesa context. These
// definitions come first on the link line, so the linker never takes offscreen_renderer.o from
// the archive (should it ever need another of its symbols, the link fails on a duplicate
// definition instead of loading OSMesa quietly), and --as-needed drops libOSMesa. The viewer
// never asks a run to render offscreen; were it to, the run fails with this message.

#include <s4c/sim/offscreen_renderer.h>

#include <s4c/controller/common.h>

namespace s4c::sim {

namespace {
[[noreturn]] void Refuse() {
  throw Error(
      "OffscreenRenderer: s4c-view draws in its window and has no offscreen (OSMesa) renderer; "
      "render key frames and videos with `s4c door` or `s4c evaluate`");
}
}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height, const RenderPasses&)
    : model_(model), width_(width), height_(height) {
  Refuse();
}

OffscreenRenderer::~OffscreenRenderer() = default;

Image OffscreenRenderer::Render(const mjData*, const std::string&, const TextOverlay&) { Refuse(); }

void OffscreenRenderer::SetPasses(const RenderPasses&) { Refuse(); }

void OffscreenRenderer::MakeCurrent() { Refuse(); }

}  // namespace s4c::sim

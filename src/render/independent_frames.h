// `--reuse none`: every frame rendered from scratch, as `render --frame N` renders it.
#pragma once

#include <memory>

#include "render/frame_renderer.h"

namespace obscura {

std::unique_ptr<FrameRenderer> make_independent_frames(const FrameRendererInputs& in);

}  // namespace obscura

// `obscura animate --reuse obscurance` for camera animations (dissertation 7.2): the camera
// moves, objects and lights stay. Each frame traces its own (native) samples as `render` does,
// seeded by frame, pixel and sample index; a native first hit on a purely diffuse surface has a
// radiance that does not depend on the eye (direct light, R IA W, emission), so the hit is
// reprojected into every other eye of its group (frames f-n .. f+n inside the rendered range) and
// its value added to the pixel it lands in where that eye sees it (render/reprojection.h). Hits on
// mirrors, glass, translucent or alpha-cut surfaces, and misses, stay in their own frame.
//
// A pixel is then (native non-diffuse sum) / native + (native diffuse / native) x (mean of every
// diffuse sample in the pixel, native and reused): the native samples alone say how much of the
// pixel is diffuse, so reused samples cannot brighten a silhouette or a mirror's edge. Only the
// active group (2n+1 frame buffers) is kept; reused sums are 64-bit fixed point, so frames do not
// depend on the thread count, and a frame depends only on its group, never on which frames were
// asked before (a restart).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "render/frame_renderer.h"

namespace obscura {

// Why camera reuse does not apply to `in` (objects or lights move, another integrator, --sparse),
// or nullopt where it does.
std::optional<std::string> camera_obscurance_reuse_refusal(const FrameRendererInputs& in);
// Throws InputError naming --reuse where camera_obscurance_reuse_refusal gives a reason.
std::unique_ptr<FrameRenderer> make_camera_obscurance_reuse(const FrameRendererInputs& in);

}  // namespace obscura

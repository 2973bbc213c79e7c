// Camera animations with the path tracer, reusing paths between neighbour frames (dissertation
// 7.1, the hit harvest of algorithm 3): every native first hit x of frame g keeps what its path
// gathered (the light sample, the lobe-sampled direction with its emission and the radiance from
// beyond), and is reprojected into each eye of its group (frames g-n .. g+n inside the rendered
// range, in the frame, seen by one shadow ray), where it is shaded again with that eye's own
// BRDF value. Two ways to combine the samples that land in a pixel of frame f:
//   havran  the plain average, each sample shaded as if frame f's eye had drawn it (Havran et
//           al.): right for diffuse surfaces, biased for glossy ones, whose directions came from
//           another eye's lobe;
//   mis     eq. 7.13 with the balance heuristic over every eye of f's group and both techniques
//           (light and lobe sampling): each sample is divided by the sum of the densities with
//           which each eye would have produced it (the point's density through each pinhole,
//           zero where that eye does not see it, times the direction's density), so the estimate
//           is unbiased for any BRDF.
// Mirror, glass and translucent lobes (delta or transmitted) stay with their native frame.
// Only the active group is kept; natives are traced in increasing frame order and each frame's
// sums are added in a fixed order, so frames do not depend on the thread count or on which
// frames were asked before.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "render/frame_renderer.h"

namespace obscura {

enum class PathReuseWeighting { kHavran, kMis };

// Throws InputError naming --reuse where path_reuse_refusal gives a reason.
std::unique_ptr<FrameRenderer> make_path_reuse(const FrameRendererInputs& in, PathReuseWeighting weighting);
// Why path reuse does not apply: not the path tracer, or the animation moves objects or lights
// (a first hit must be the same point with the same light in every frame); nullopt where it does.
std::optional<std::string> path_reuse_refusal(const FrameRendererInputs& in);

inline constexpr uint32_t kMaxPathReuseFrames = 16;  // n; MIS shoots 4n visibility rays per hit

}  // namespace obscura

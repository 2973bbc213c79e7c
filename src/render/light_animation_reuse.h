// `--reuse obscurance` for light animations (dissertation 7.3): the camera and every object
// still, lights moving or changing (point and directional light tracks, area-light emissions).
// Obscurances decouple direct from indirect light, so the first hits, the mirror and glass paths
// and their W are recorded once (render/recorded_paths.h) and each frame only lights them: its
// shadow rays, its own ambient term (Rave and IA, analytic or light-shot, 4.6) and emissions. A
// frame equals the from-scratch render of that frame (`render --frame N`, same settings) bit for
// bit: the same samples in the same batches, lit by the same code.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "render/frame_renderer.h"

namespace obscura {

// Why the light-animation reuse does not apply to these inputs (the integrator is not
// obscurance, an object or the camera moves, --sparse), or nullopt when it does.
std::optional<std::string> light_animation_reuse_refusal(const FrameRendererInputs& in);

// Throws InputError naming --reuse where light_animation_reuse_refusal gives a reason.
std::unique_ptr<FrameRenderer> make_light_animation_reuse(const FrameRendererInputs& in);

}  // namespace obscura

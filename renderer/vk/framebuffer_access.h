// How the host reaches a Vulkan renderer's framebuffer (vk/framebuffer.h),
// apart so that the renderers' headers need not include Vulkan's.
#pragma once

namespace vkvr::gpu {

// Auto writes the background into and reads the picture from a linear,
// host-visible image where the device supports the renderer's use of one
// (lavapipe does), else through a buffer and two copies; Staged always takes
// the buffer (the portable path, kept testable).
enum class FramebufferAccess { Auto, Staged };

}  // namespace vkvr::gpu

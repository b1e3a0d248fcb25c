// glTF's numeric codes that volskin's writers put into files, in one place
// (the parser's macros stay inside gltf/).
#pragma once

namespace volskin::gltf_code {

constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;                                // bufferView.target
constexpr int kFloat = 5126, kUnsignedByte = 5121, kUnsignedShort = 5123, kUnsignedInt = 5125;  // componentType

}  // namespace volskin::gltf_code

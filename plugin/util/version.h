#pragma once

namespace accattack {
inline constexpr const char* kVersion = ACC_ATTACK_VERSION;
}  // namespace accattack

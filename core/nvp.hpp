#pragma once

/// RGBDLAB_NVP names a field for a Config's `Serialize(Archive*)`; core/config_io.hpp reads and
/// writes it. Kept apart so that headers declaring Configs need not include yaml-cpp.

namespace rgbdlab {

/// A named reference to one field, made by RGBDLAB_NVP.
template <typename T>
struct NameValue {
  const char* name;
  T* value;
};

}  // namespace rgbdlab

#define RGBDLAB_NVP(field)                \
  ::rgbdlab::NameValue<decltype(field)> { \
#field, &(field)                      \
  }

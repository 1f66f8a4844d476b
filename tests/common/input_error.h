// The message of the InputError a call throws, for the tests of bad input.
#pragma once

#include "common/error.h"

#include <string>

namespace cocoa::testing
{
  /// The message of the InputError that @p f() throws ("" if it throws
  /// none: a test that looks for a name in it then fails).
  template <class F>
  std::string
  input_error_of(F f)
  {
    try
      {
        f();
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace cocoa::testing

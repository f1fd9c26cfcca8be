// SPDX-License-Identifier: MIT
#include "models/model_breaks.h"

namespace jb {

ModelBreaks g_model_breaks;

}  // namespace jb

// All kernel families, for the files that register or call every kernel
// (the gufunc tables include only their own family).
#pragma once

#include "kernels/algebra.hpp"
#include "kernels/common.hpp"
#include "kernels/conversions.hpp"
#include "kernels/rotation.hpp"

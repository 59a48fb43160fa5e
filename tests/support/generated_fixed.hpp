// The compiled fixed-mode MEPaM functions the tests call, declared extern:
// generated_mepam instantiates them once, so a test file does not compile the
// large templates again.
#pragma once

#include "mepam_fixed.hpp"

#define PKMDYN_EXTERN_FIXED(name, ...) extern template int pkmdyn::mepam::fixed::name<double>(__VA_ARGS__);
#define PKMDYN_D const double*
PKMDYN_EXTERN_FIXED(idm_ki_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D,
                    PKMDYN_D, PKMDYN_D, double*)
PKMDYN_EXTERN_FIXED(pipeline_ki_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*,
                    double*, double*)
PKMDYN_EXTERN_FIXED(pipeline_noc_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*,
                    double*, double*)
PKMDYN_EXTERN_FIXED(inertia_noc_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*)
PKMDYN_EXTERN_FIXED(inertia_ki_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*)
PKMDYN_EXTERN_FIXED(ddm_noc_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*, double*)
PKMDYN_EXTERN_FIXED(ddm_ki_full, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*, double*)
PKMDYN_EXTERN_FIXED(ddm_noc_base, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*, double*)
PKMDYN_EXTERN_FIXED(ddm_ki_base, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, PKMDYN_D, double*, double*)
#undef PKMDYN_D
#undef PKMDYN_EXTERN_FIXED

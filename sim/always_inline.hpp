// GCC declines to inline some of the small functions that the hot loops call once per partner
// or per particle (contact tests, drifts, the shell test, the Gaussian draw) and then reloads the
// state's array pointers at every call: marked functions are inlined whatever its estimate.
#pragma once
#if defined(__GNUC__)
#define GRANSEG_ALWAYS_INLINE [[gnu::always_inline]] inline
#else
#define GRANSEG_ALWAYS_INLINE inline
#endif

/* Force-included into the release wheel's C++ (MIPWARP_PORTABLE_WHEEL): binds
   hypotf to glibc's first version of it rather than the one of glibc 2.35, so
   the wheel's glibc floor is what it cannot avoid (pthread and dl moved into
   glibc 2.34's libc.so.6), not one math function. */
__asm__(".symver hypotf,hypotf@GLIBC_2.2.5");

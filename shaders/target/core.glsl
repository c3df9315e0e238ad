// The prelude of desktop GL (GLSL 3.30 / 4.00 core), before every other file of a program.
// A texel array (gl::BufferTexture) is a buffer texture here: texel i is texelFetch(b, i), one
// bounds-checked gather on llvmpipe (a 2D fetch costs it 8 scalar lookups: shaders/README.md).
#define FLOAT_BUFFER samplerBuffer
#define UINT_BUFFER usamplerBuffer
#define FETCH(b, i) texelFetch(b, i)

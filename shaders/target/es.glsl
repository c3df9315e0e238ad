// The prelude of OpenGL ES 3.0 and WebGL2 (GLSL ES 3.00), before every other file of a program.
// Every number the passes compute is a 32-bit float or int, as on the desktop: ES's default
// precisions (mediump float in fragment shaders, lowp samplers, whose fetches return lowp) would
// lose the certified bounds' meaning.
precision highp float;
precision highp int;
precision highp sampler2D;
precision highp usampler2D;
// ES has no buffer textures: a texel array (gl::BufferTexture) is a 2D texture of rows of
// ES_ROW_TEXELS (gl::kEsRowTexels, 4096) texels, texel i at (i mod 4096, i / 4096).
#define FLOAT_BUFFER sampler2D
#define UINT_BUFFER usampler2D
#define FETCH(b, i) texelFetch(b, ivec2((i) & 4095, (i) >> 12), 0)

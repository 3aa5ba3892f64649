/* The G-buffer's encoding: what the renderer's position and normal targets hold in w. One
 * definition, read by the shaders (prepended after the prelude, runtime_gl/src/renderer.cpp)
 * and by C++ (RenderOutput's decoders, aof_gl/renderer.h): plain macros of float literals,
 * which GLSL 4.50 and C++ both read. */
#ifndef AOF_GBUFFER_ENCODING_H
#define AOF_GBUFFER_ENCODING_H

/* position.w: what the pixel shows */
#define AOF_GBUFFER_NOTHING 0.0      /* the background */
#define AOF_GBUFFER_RECEIVER 1.0     /* a surface that receives occlusion */
#define AOF_GBUFFER_NON_RECEIVER 0.5 /* a surface that receives none ("receives": false) */

/* normal.w: whose surface it is: the ground, or scene object i as i + AOF_GBUFFER_FIRST_OBJECT
 * (small integers, exact in a float target) */
#define AOF_GBUFFER_GROUND 1.0
#define AOF_GBUFFER_FIRST_OBJECT 2.0

#endif

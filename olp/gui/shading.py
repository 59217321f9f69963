"""Lighting for the 3D view: a key light and a fill light fixed to the camera, soft ambient and a
little specular, two-sided; closer to what CAD and OLP tools show than pyqtgraph's 'shaded'.

Lit per vertex (meshes are split at sharp edges, so flat faces stay flat): software OpenGL
(Mesa llvmpipe) pays for every fragment instruction, and this keeps the view above 30 frames/s.
"""

from __future__ import annotations

from functools import lru_cache

from pyqtgraph.opengl import shaders

VERTEX = """
uniform mat4 u_mvp;
uniform mat3 u_normal;
attribute vec4 a_position;
attribute vec3 a_normal;
attribute vec4 a_color;
varying vec4 v_front;
varying vec4 v_back;

vec3 lit(vec3 n, vec3 base) {
    vec3 key = normalize(vec3(-0.35, 0.55, 0.75));
    vec3 fill = normalize(vec3(0.6, -0.3, 0.45));
    float diffuse = 0.62 * max(dot(n, key), 0.0) + 0.22 * max(dot(n, fill), 0.0);
    vec3 halfway = normalize(key + vec3(0.0, 0.0, 1.0));
    float specular = 0.16 * pow(max(dot(n, halfway), 0.0), 24.0);
    return min(base * (0.30 + diffuse) + vec3(specular), vec3(1.0));
}

void main() {
    vec3 n = normalize(u_normal * a_normal);
    v_front = vec4(lit(n, a_color.rgb), a_color.a);
    v_back = vec4(lit(-n, a_color.rgb), a_color.a);
    gl_Position = u_mvp * a_position;
}
"""

FRAGMENT = """
#ifdef GL_ES
precision mediump float;
#endif
varying vec4 v_front;
varying vec4 v_back;
void main() {
    gl_FragColor = gl_FrontFacing ? v_front : v_back;
}
"""


@lru_cache(maxsize=1)
def cad_shader() -> shaders.ShaderProgram:
    return shaders.ShaderProgram("olp_cad", [
        shaders.VertexShader(VERTEX),
        shaders.FragmentShader(FRAGMENT),
    ])

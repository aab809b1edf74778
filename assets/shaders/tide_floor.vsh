; The fixed-function pixel stage after a vertex shader: the floor's tiles scroll with the
; time (oT0, read by texture stage 0), its colour and a warm specular (oD0, oD1: the pixel
; stage adds oD1 under SPECULARENABLE) and a fog factor the shader computes per vertex from
; the camera-space depth (oFog: with table fog off D3D9 takes it as the factor, whatever
; FOGVERTEXMODE says). The DirectX 8 form: its inputs come from the declaration given
; with it (the scene file's: v0 position, v1 texcoord0).
;   c0-c3 world-view-projection (bound)   c4-c7 world-view (bound)   c8.x the time (bound)
;   c9  (u, v) scroll per second          c10 (fog end, 1 / (end - start), 0, 0)
;   c11 the diffuse colour                c12 the specular colour
vs.1.1
m4x4 oPos, v0, c0        ; clip position
m4x3 r0.xyz, v0, c4      ; camera-space position
mov r1, c8               ; the time in r1.x
mad oT0.xy, c9, r1.x, v1 ; scrolled texture coordinates
sub r2.x, c10.x, r0.z    ; fog end - z
mul oFog, r2.x, c10.y    ; linear fog: (end - z) / (end - start)
mov oD0, c11
mov oD1, c12

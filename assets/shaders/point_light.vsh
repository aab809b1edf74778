; D3D9's fixed-function per-vertex lighting for one point light, written in vs_1_1: the
; diffuse and ambient terms with attenuation 1 / (att0 + att1 d + att2 d^2), the global
; ambient and the emissive (no specular, no range cut: the light reaches every vertex).
; Lit in world space: the same dot products and distances as D3D9's camera space under a
; rigid view. Constants:
;   c0-c3  world-view-projection (bound)      c10-c13 world (bound)
;   c4     light position (world, w = 1)      c5  light diffuse * material diffuse
;   c6     light ambient * material ambient   c7  (att0, att1, att2, 0)
;   c8     global ambient * material ambient + material emissive
;   c9     (0, 0, 0, material diffuse alpha)
vs_1_1
dcl_position v0
dcl_normal v3
m4x4 oPos, v0, c0     ; clip position
m4x3 r8.xyz, v0, c10  ; world position
mov r8.w, c9.w
m3x3 r9.xyz, v3, c10  ; world normal (a rigid world matrix)
sub r0, c4, r8        ; to the light
dp3 r1.x, r0, r0      ; d^2
rsq r1.y, r1.x        ; 1 / d
mul r0, r0, r1.y      ; L
dp3 r2.x, r9, r0      ; N.L
max r2.x, r2.x, c9.x  ; clamped at 0
mov r4, r1.x
mov r5, r1.y
dst r3, r4, r5        ; (1, d, d^2, 1 / d)
dp3 r3.x, r3, c7      ; att0 + att1 d + att2 d^2
rcp r3.x, r3.x        ; the attenuation
mul r6, c5, r2.x      ; Ld Cd (N.L)
add r6, r6, c6        ; + La Ca
mad r7, r6, r3.x, c8  ; * attenuation + Ga Ca + Ce
mov oD0.xyz, r7
mov oD0.w, c9.w       ; alpha: the material's diffuse alpha

; D3D9's fixed-function per-vertex lighting for one point light, written in vs_1_1: the
; diffuse and ambient terms with attenuation 1 / (att0 + att1 d + att2 d^2) and the range
; cut, the global ambient and the emissive (no specular). Lit in camera space, as D3D9
; lights, from the values the engine binds (a scene file's bind_* fields):
;   c0-c3   world-view-projection        c4-c7   world-view
;   c8-c12  the material: diffuse, ambient, specular, emissive, (power, 0, 0, 0)
;   c13-c18 light 0: position, direction, diffuse, specular, ambient, (att0, att1, att2, range)
; and two host constants: c20 the global ambient (D3DRS_AMBIENT), c21 zero.
vs_1_1
dcl_position v0
dcl_normal v3
m4x4 oPos, v0, c0     ; clip position
m4x3 r8.xyz, v0, c4   ; camera-space position
m3x3 r9.xyz, v3, c4   ; camera-space normal (a rigid world-view)
sub r0.xyz, c13, r8   ; to the light
dp3 r1.x, r0, r0      ; d^2
rsq r1.y, r1.x        ; 1 / d
mul r0.xyz, r0, r1.y  ; L
dp3 r2.x, r9, r0      ; N.L
max r2.x, r2.x, c21.x ; clamped at 0
mov r4, r1.x
mov r5, r1.y
dst r3, r4, r5        ; (1, d, d^2, 1 / d)
sge r2.y, c18.w, r3.y ; within range
dp3 r3.x, r3, c18     ; att0 + att1 d + att2 d^2
rcp r3.x, r3.x        ; the attenuation
mul r3.x, r3.x, r2.y  ; 0 past the range
mov r10, c15
mul r6, r10, c8       ; Ld Cd
mul r6, r6, r2.x      ; Ld Cd (N.L)
mov r11, c17
mad r6, r11, c9, r6   ; + La Ca
mov r7, c20
mul r7, r7, c9        ; Ga Ca
add r7, r7, c11       ; + Ce
mad r7, r6, r3.x, r7  ; (Ld Cd (N.L) + La Ca) * attenuation + Ga Ca + Ce
mov oD0.xyz, r7
mov oD0.w, c8.w       ; alpha: the material's diffuse alpha

; The Lighthouse keeper's sea as a vs_1_1 + ps_1_1 pair (key P in the game; sea.psh is the
; pixel half). One travelling wave h = A sin(kx x + kz z - w t) displaces the grid (sin by
; its Taylor series to x^7 after wrapping the phase into [-pi, pi), as the seed's
; Ripple.vsh does; one constant per instruction, vs_1_1's single read port); the lighthouse beam lights it per vertex (distance attenuation, N.L
; with the flat normal, a linear cone falloff standing in for D3D9's spot power); the
; ripple map scrolls in oT0, the sky glow maps flat over the sea in oT1; oFog is range fog.
; Bound: c0-c3 world-view-projection, c4-c7 world-view, c8.x time, c9-c14 the beam.
; Host: c16 wave (kx, kz, w, A), c17 (1/2pi, 2pi, pi, 0.5), c18 Taylor (1, -1/6, 1/120,
; -1/5040), c19 (tiles, drift u, drift v, 0), c20 the sea's own colour, c21 the cone
; (cos outer, 1 / (cos inner - cos outer)), c22 fog (end, 1 / (end - start)), c23 (0, 1, 0, 0).
vs_1_1
dcl_position v0
dcl_texcoord v1
mul r0.x, v0.x, c16.x
mad r0.x, v0.z, c16.y, r0.x
mov r0.z, c8.x
mul r0.y, r0.z, c16.z
add r0.x, r0.x, -r0.y
mul r0.x, r0.x, c17.x
add r0.x, r0.x, c17.w
frc r1.xy, r0.x
mul r1.x, r1.x, c17.y
add r1.x, r1.x, -c17.z
mul r2.x, r1.x, r1.x
mul r3.x, r2.x, c18.w
add r3.x, r3.x, c18.z
mad r3.x, r2.x, r3.x, c18.y
mad r3.x, r2.x, r3.x, c18.x
mul r3.x, r3.x, r1.x
mov r4, v0
mad r4.y, r3.x, c16.w, v0.y
m4x4 oPos, r4, c0
m4x4 r5, r4, c4
; the beam
add r6, c9, -r5
dp3 r7.x, r6, r6
rsq r7.y, r7.x
mul r6, r6, r7.y
dst r8, r7.xxxx, r7.yyyy
dp3 r8.x, r8, c14
rcp r8.x, r8.x
dp3 r9.x, -r6, c10
add r9.x, r9.x, -c21.x
mul r9.x, r9.x, c21.y
max r9.x, r9.x, c23.x
min r9.x, r9.x, c23.y
mov r3, c23
m3x3 r10.xyz, r3, c4
dp3 r11.x, r10, r6
max r11.x, r11.x, c23.x
mul r11.x, r11.x, r8.x
mul r11.x, r11.x, r9.x
mul r7, c11, r11.x
add oD0, r7, c20
; texture coordinates
mul r1.xy, r0.z, c19.yz
mad oT0.xy, v1.xy, c19.xx, r1.xy
mov oT1.xy, v1.xy
; range fog
dp3 r2.x, r5, r5
rsq r2.y, r2.x
mul r2.x, r2.x, r2.y
add r2.x, c22.x, -r2.x
mul oFog, r2.x, c22.y

; Ripple.vsh, the seed's listing (its lines verbatim but two, marked [engine]) and the
; completion the ripple program uses (marked below). Constants, as the seed lists them:
;
vs_1_1 ; [engine] the seed comments its version line out (";vs.1.1") and uses dcl_ (vs_1_1)
; Constants:
;
; c0-c3 - View+Projection matrix
;
; c4.x - time
; c4.y - 0
; c4.z - 0.5
; c4.w - 1.0
;
; c7.x - pi
; c7.y - 1/2pi
; c7.z - 2pi
; c7.w - 0.05
;
; c10 - first 4 taylor coefficients for sin(x)
; c11 - first 4 taylor coefficients for cos(x)

dcl_position v0
; Decompress position
mov r0.x, v0.x
mov r0.y, c4.w ; 1
mov r0.z, v0.y
mov r0.w, c4.w ; 1

; Compute theta from distance and time
mov r4.xz, r0 ; xz
mov r4.y, c4.y ; y = 0
dp3 r4.x, r4, r4 ; d2
rsq r4.x, r4.x
rcp r4.x, r4.x
mul r4.xyz, r4, c4.x ; scale by time

; clamp theta to -pi..pi
add r4.x, r4.x, c7.x
mul r4.x, r4.x, c7.y
frc r4.xy, r4.x ; [engine] the seed writes `fract`: vs_1_1's name is frc
mul r4.x, r4.x, c7.z
add r4.x, r4.x, -c7.x

; Compute first 4 values in sin and cos series
mov r5.x, c4.w ; d^0
mov r4.x, r4.x ; d^1

; --- the completion (the seed's listing stops here) ---
mul r5.y, r4.x, r4.x ; d^2
mul r4.y, r4.x, r5.y ; d^3
mul r5.z, r5.y, r5.y ; d^4
mul r4.z, r4.y, r5.y ; d^5
mul r5.w, r5.z, r5.y ; d^6
mul r4.w, r4.z, r5.y ; d^7
dp4 r0.y, r4, c10 ; sin(theta)
dp4 r6.x, r5, c11 ; cos(theta)
mul r0.y, r0.y, c7.w ; height = 0.05 sin(theta)
add r6.x, c4.w, -r6.x ; 1 - cos(theta)
mul oD0, r6.x, c4.z ; colour (1 - cos(theta)) / 2
m4x4 oPos, r0, c0 ; the view-projection transform

; The game's light halos (game/src/glow.rs): each glow quad's colour flickers with a
; triangle wave of the time at its own rate and phase, set per glow as ShaderConstants
; (every glow is one instanced draw). The fixed-function pixel stage follows: the glow
; texture (stage 0) MODULATE oD0, blended additively. oFog is 1: a light, not a surface in
; the haze (fogging an additive glow would add the fog colour).
;   c0-c3 world-view-projection (bound)    c4.x the time, seconds (bound)
;   c8  the glow's colour (per glow)       c9  (rate, phase, depth, 1 - depth / 2) (per glow)
;   c10 (2, -1, 1, 0)
vs_1_1
dcl_position v0
dcl_texcoord v7
m4x4 oPos, v0, c0            ; clip position
mov r0, c4                   ; the time in r0.x
mad r1.y, r0.x, c9.x, c9.y   ; time * rate + phase
frc r1.y, r1.y               ; its fraction f
mad r1.x, r1.y, c10.x, c10.y ; 2 f - 1
max r1.x, r1.x, -r1.x        ; |2 f - 1|: a triangle wave in [0, 1]
mad r1.x, r1.x, c9.z, c9.w   ; brightness 1 + depth (wave - 1/2)
mul oD0, c8, r1.x
mov oT0, v7
mov oFog, c10.z

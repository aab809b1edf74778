//! The lighthouse keeper: sweep the beam over the night sea to guide lantern boats past the
//! rocks into the harbour. A lit boat steers for the harbour; an unlit one wanders. Stones
//! (click / Space) start ripples that push boats away. Three boats lost and the night is over.

use std::path::{Path, PathBuf};

use engine::app::{Game, Key, MouseButton, Step};
use engine::audio::Audio;
use engine::glam::{DVec3, Quat, Vec2, Vec3, Vec4};
use engine::overlay::OverlayText;
use engine::reference::lighting::{attenuation, light_to_view, spot_factor};
use engine::{Light, LightingMode, Scene, Transform, WaterWaves, WaveSource};

use crate::level::{self, Level, HARBOUR, HARBOUR_HALF_WIDTH, LAMP, SEA};
use crate::rng::Rng;

/// A boat and its lantern.
#[derive(Clone, Debug)]
pub struct Boat {
    entity: hecs::Entity,
    lantern: hecs::Entity,
    glow: Option<hecs::Entity>,
    /// Position on the water.
    pub position: Vec2,
    heading: f32,
    speed: f32,
    /// Seconds it was in the beam.
    pub lit_seconds: f32,
}

/// Counters a test (or a curious player) can read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Boats brought into the harbour.
    pub saved: u32,
    /// Of those, boats that were in the beam at some point (guided).
    pub guided: u32,
    /// Boats lost on rocks or at sea.
    pub lost: u32,
    /// Ripples started (stones, wrecks, arrivals).
    pub ripples: u32,
    /// Boats that set out.
    pub spawned: u32,
}

/// The game.
pub struct Lighthouse {
    level: Level,
    assets: PathBuf,
    seed: u64,
    rng: Rng,
    boats: Vec<Boat>,
    /// Score (boats saved this night).
    pub score: u32,
    /// Boats that may still be lost.
    pub lives: u32,
    /// Counters.
    pub tally: Tally,
    stones: f32,
    aim: Vec2,
    spawn_in: f64,
    time: f64,
    game_over: bool,
    stone_ripples: Vec<(Vec2, f64)>,
    pending_sounds: Vec<&'static str>,
    last_mouse: Vec2,
    /// The pre-transformed night sky, fitted to the window in `update`.
    sky: Option<crate::sky::Sky>,
}

impl Lighthouse {
    /// Removes every texture from the level, and gives boats that come later none: the
    /// form of the level the peer comparison shares with Bevy (see [`Level::strip_textures`]).
    pub fn strip_textures(&mut self) {
        self.level.strip_textures();
    }

    /// Turns the sea mist off (D3D9's default fog states) and removes the misty sky: the
    /// peer comparison's shared description has neither.
    pub fn strip_fog(&mut self) {
        crate::sky::remove(&mut self.level.scene, &mut self.sky);
        let d = engine::RenderStates::default();
        let s = &mut self.level.scene.states;
        s.fog_enable = d.fog_enable;
        s.fog_color = d.fog_color;
        s.fog_vertex_mode = d.fog_vertex_mode;
        s.fog_table_mode = d.fog_table_mode;
        s.fog_start = d.fog_start;
        s.fog_end = d.fog_end;
        s.fog_density = d.fog_density;
        s.range_fog_enable = d.range_fog_enable;
    }

    /// Turns every light's shadow maps off (the engine's extension): the peer comparison's
    /// shared description has no shadows (Bevy's lights draw without theirs).
    pub fn strip_shadows(&mut self) {
        for l in self.level.scene.world.query_mut::<&mut engine::Light>() {
            l.casts_shadows = false;
        }
    }

    /// A new night on `level` with a seeded random generator; assets from `assets`.
    pub fn new(level: u32, seed: u64, assets: &Path) -> Result<Self, String> {
        let mut rng = Rng::new(seed);
        let level = level::build(level, &mut rng, assets)?;
        Ok(Self {
            level,
            assets: assets.to_path_buf(),
            seed,
            rng,
            boats: Vec::new(),
            score: 0,
            lives: 3,
            tally: Tally::default(),
            stones: 3.0,
            aim: Vec2::new(0.0, 16.0),
            spawn_in: 0.5,
            time: 0.0,
            game_over: false,
            stone_ripples: Vec::new(),
            pending_sounds: Vec::new(),
            last_mouse: Vec2::ZERO,
            sky: None,
        })
    }

    /// Plays the fixed 1/60 s steps numbered `steps` with no input: boats come out, nobody
    /// aims (`game fps` warms up this way, and the peer comparison's level 1 is this).
    pub fn play_unattended(&mut self, steps: std::ops::Range<u64>, audio: &mut Audio) {
        let input = engine::app::Input::default();
        for step in steps {
            let mut s = Step {
                input: &input,
                dt: 1.0 / 60.0,
                step,
                audio,
                quit: false,
            };
            self.update(&mut s);
        }
    }

    /// A one-line summary of the state (`key=value` pairs), for tests and headless runs.
    pub fn summary(&self) -> String {
        format!(
            "level={} score={} lives={} saved={} guided={} lost={} ripples={} spawned={} boats={} game_over={} time={:.4}",
            self.level.number,
            self.score,
            self.lives,
            self.tally.saved,
            self.tally.guided,
            self.tally.lost,
            self.tally.ripples,
            self.tally.spawned,
            self.boats.len(),
            self.game_over,
            self.time
        )
    }

    fn restart(&mut self, level: u32) {
        match Lighthouse::new(level, self.seed.wrapping_add(1), &self.assets) {
            Ok(fresh) => *self = fresh,
            Err(e) => eprintln!("restart failed: {e}"),
        }
    }

    fn ripple(&mut self, at: Vec2, amplitude: f32, wavenumber: f32) {
        let time = self.time;
        if let Ok(mut waves) = self
            .level
            .scene
            .world
            .get::<&mut WaterWaves>(self.level.water)
        {
            waves.prune(time, 0.004);
            waves.add(WaveSource {
                position: at,
                amplitude,
                wavenumber,
                angular_frequency: wavenumber * 1.2,
                spatial_damping: 0.35,
                temporal_damping: 0.45,
                start_time: time,
                ..Default::default()
            });
        }
        self.tally.ripples += 1;
    }

    fn beam(&self) -> Light {
        self.level
            .scene
            .world
            .get::<&Light>(self.level.beam)
            .map(|l| *l)
            .unwrap_or_default()
    }

    /// How strongly `beam` (world space) lights a point on the water (D3D9 attenuation x
    /// spot factor).
    fn beam_at(l: &engine::reference::RefLight, p: Vec2) -> f64 {
        let point = DVec3::new(p.x as f64, 0.3, p.y as f64);
        let to_light = l.position - point;
        let d = to_light.length();
        attenuation(l, d) * spot_factor(l, to_light / d.max(1e-9))
    }

    fn spawn_boat(&mut self) {
        let first = self.tally.spawned == 0;
        let x = if first {
            0.0
        } else {
            self.rng.range(-12.0, 12.0)
        };
        let heading = if first {
            0.0
        } else {
            self.rng.range(-0.35, 0.35)
        };
        let hue = self.rng.range(0.0, std::f32::consts::TAU);
        let colour = Vec4::new(
            0.6 + 0.3 * hue.cos(),
            0.45 + 0.3 * (hue + 2.0).cos(),
            0.3,
            1.0,
        );
        let (entity, lantern, glow) = self.level.spawn_boat(colour);
        let speed = 2.0 + 0.08 * self.score as f32;
        self.boats.push(Boat {
            entity,
            lantern,
            glow,
            position: Vec2::new(x, SEA - 2.0),
            heading,
            speed,
            lit_seconds: 0.0,
        });
        self.tally.spawned += 1;
    }

    fn steer(&mut self, dt: f32) {
        let mut outcomes = Vec::new();
        let beam = light_to_view(&self.beam(), &engine::glam::DMat4::IDENTITY);
        let lit: Vec<bool> = self
            .boats
            .iter()
            .map(|b| Self::beam_at(&beam, b.position) > 0.05)
            .collect();
        for (i, boat) in self.boats.iter_mut().enumerate() {
            // heading 0 = towards -z (home); positive turns towards +x
            if lit[i] {
                boat.lit_seconds += dt;
                let to_harbour = HARBOUR - boat.position;
                let want = to_harbour.x.atan2(-to_harbour.y);
                let turn = (want - boat.heading).clamp(-1.5 * dt, 1.5 * dt);
                boat.heading += turn;
            } else {
                boat.heading += self.rng.range(-0.9, 0.9) * dt;
            }
            for (at, t0) in &self.stone_ripples {
                let away = boat.position - *at;
                let age = self.time - t0;
                if age < 3.0 && away.length() < 4.5 {
                    let want = away.x.atan2(-away.y);
                    boat.heading += (want - boat.heading).clamp(-2.0 * dt, 2.0 * dt);
                }
            }
            let speed = boat.speed * if lit[i] { 1.2 } else { 0.8 };
            let dir = Vec2::new(boat.heading.sin(), -boat.heading.cos());
            boat.position += dir * speed * dt;
            let p = boat.position;
            if self
                .level
                .rocks
                .iter()
                .any(|r| r.position.distance(p) < r.radius + 0.8)
            {
                outcomes.push((i, false));
            } else if p.y < HARBOUR.y + 0.5 && (p.x - HARBOUR.x).abs() < HARBOUR_HALF_WIDTH {
                outcomes.push((i, true));
            } else if p.x.abs() > SEA || p.y < -SEA || p.y > SEA + 1.0 {
                outcomes.push((i, false));
            }
        }
        self.stone_ripples.retain(|(_, t0)| self.time - t0 < 3.0);
        for (i, saved) in outcomes.into_iter().rev() {
            let boat = self.boats.remove(i);
            let _ = self.level.scene.world.despawn(boat.entity);
            let _ = self.level.scene.world.despawn(boat.lantern);
            if let Some(glow) = boat.glow {
                let _ = self.level.scene.world.despawn(glow);
            }
            if saved {
                self.score += 1;
                self.tally.saved += 1;
                if boat.lit_seconds > 0.5 {
                    self.tally.guided += 1;
                }
                self.ripple(boat.position, 0.08, 7.0);
            } else {
                self.tally.lost += 1;
                self.lives = self.lives.saturating_sub(1);
                self.ripple(boat.position, 0.25, 5.0);
            }
            self.pending_sounds
                .push(if saved { "bell" } else { "crash" });
        }
    }
}

/// The sound effects and ambience the game plays (files under `assets/audio/`).
pub const SOUNDS: [&str; 4] = ["waves", "splash", "bell", "crash"];

impl Lighthouse {
    fn aim_controls(&mut self, step: &Step<'_>) {
        let input = step.input;
        let dt = step.dt as f32;
        if input.mouse != self.last_mouse {
            self.last_mouse = input.mouse;
            let camera = engine::Camera::active(&self.level.scene.world);
            if let Some(hit) = camera.and_then(|c| input.pick_plane_y(&c, 0.0)) {
                self.aim = Vec2::new(hit.x as f32, hit.z as f32);
            }
        }
        let mut d = Vec2::ZERO;
        for (key, dir) in [
            (Key::Left, Vec2::NEG_X),
            (Key::Right, Vec2::X),
            (Key::Up, Vec2::Y),
            (Key::Down, Vec2::NEG_Y),
        ] {
            if input.is_down(key) {
                d += dir;
            }
        }
        self.aim = (self.aim + d * 2.0 * dt).clamp(Vec2::splat(-SEA), Vec2::splat(SEA));
        let aim = self.aim;
        if let Ok(mut beam) = self.level.scene.world.get::<&mut Light>(self.level.beam) {
            let adjust = |v: &mut f32, down: Key, up: Key, rate: f32, lo: f32, hi: f32| {
                if input.is_down(down) {
                    *v -= rate * dt;
                }
                if input.is_down(up) {
                    *v += rate * dt;
                }
                *v = v.clamp(lo, hi);
            };
            adjust(
                &mut beam.theta,
                Key::Char('Q'),
                Key::Char('E'),
                0.3,
                0.02,
                2.5,
            );
            adjust(
                &mut beam.phi,
                Key::Char('A'),
                Key::Char('D'),
                0.3,
                0.05,
                3.0,
            );
            beam.phi = beam.phi.max(beam.theta + 0.02);
            adjust(
                &mut beam.range,
                Key::Char('F'),
                Key::Char('R'),
                10.0,
                5.0,
                80.0,
            );
            adjust(
                &mut beam.falloff,
                Key::Char('G'),
                Key::Char('T'),
                1.0,
                0.1,
                8.0,
            );
            beam.direction = (Vec3::new(aim.x, 0.0, aim.y) - LAMP).normalize();
        }
    }

    fn place_boats(&mut self) {
        let time = self.time;
        let world = &self.level.scene.world;
        let Ok(waves) = world.get::<&WaterWaves>(self.level.water) else {
            return;
        };
        for boat in &self.boats {
            let p = DVec3::new(boat.position.x as f64, 0.0, boat.position.y as f64);
            let (surface, _) = engine::reference::water::water_surface(&waves, time, p, true);
            let at = Vec3::new(boat.position.x, surface.y as f32, boat.position.y);
            if let Ok(mut t) = world.get::<&mut Transform>(boat.entity) {
                *t = Transform::from_scale_rotation_translation(
                    Vec3::splat(1.8),
                    Quat::from_rotation_y(-boat.heading),
                    at,
                );
            }
            if let Ok(mut l) = world.get::<&mut Light>(boat.lantern) {
                l.position = at + Vec3::new(0.0, 1.2, 0.0);
            }
            if let (Some(glow), Some(glows)) = (boat.glow, &self.level.glows) {
                if let Ok(mut t) = world.get::<&mut Transform>(glow) {
                    *t = glows.transform(at + Vec3::new(0.0, 1.2, 0.0), crate::level::LANTERN_GLOW);
                }
            }
        }
    }
}

impl Game for Lighthouse {
    fn update(&mut self, step: &mut Step<'_>) {
        if step.step == 0 {
            step.audio.play_loop("waves", 0.35);
        }
        let dt = step.dt;
        self.time += dt;
        self.level.scene.time.seconds = self.time;
        self.level.scene.time.delta = dt;
        crate::sea::animate(&mut self.level.scene, self.level.water, self.time);
        let input = step.input;
        if self.level.scene.states.fog_enable {
            crate::sky::fit(&mut self.level.scene, &mut self.sky, input.window_size);
        }
        if self.game_over {
            if input.just_pressed(Key::Enter) {
                self.restart(self.level.number);
            }
            return;
        }
        if input.just_pressed(Key::Char('L')) {
            let states = &mut self.level.scene.states;
            states.lighting_mode = match states.lighting_mode {
                LightingMode::PerVertex => LightingMode::PerPixel,
                LightingMode::PerPixel => LightingMode::PerVertex,
            };
        }
        if input.just_pressed(Key::Char('P')) {
            let level = &mut self.level;
            level.asm_sea.toggle(&mut level.scene, level.water);
        }
        for (key, level) in [(Key::Char('1'), 1), (Key::Char('2'), 2)] {
            if input.just_pressed(key) {
                self.restart(level);
                return;
            }
        }
        self.aim_controls(step);
        self.stones = (self.stones + dt as f32 / 4.0).min(3.0);
        let throw = input.just_pressed(Key::Space) || input.button_pressed(MouseButton::Left);
        if throw && self.stones >= 1.0 {
            self.stones -= 1.0;
            let at = self.aim;
            self.ripple(at, 0.15, 6.0);
            self.stone_ripples.push((at, self.time));
            step.audio.play("splash", 0.7);
        }
        let t = self.time as f32;
        for (lamp, position, phase) in &self.level.lamps {
            if let Ok(mut l) = self.level.scene.world.get::<&mut Light>(*lamp) {
                let a = t * 0.6 + phase;
                l.position = *position;
                l.direction = Vec3::new(0.6 * a.sin(), -1.0, 0.6 * a.cos()).normalize();
            }
        }
        self.spawn_in -= dt;
        if self.spawn_in <= 0.0 {
            self.spawn_boat();
            self.spawn_in = (7.0 - 0.5 * self.score as f64).max(2.0);
        }
        self.steer(dt as f32);
        self.place_boats();
        for sound in self.pending_sounds.drain(..) {
            step.audio.play(sound, 0.6);
        }
        if self.lives == 0 {
            self.game_over = true;
        }
    }

    fn scene(&self) -> &Scene {
        &self.level.scene
    }

    fn overlay(&self, text: &mut OverlayText, size: (u32, u32)) {
        let s = (size.1 as f32 / 360.0).floor().max(1.0);
        let beam = self.beam();
        text.line(
            format!(
                "SCORE {}   LIVES {}   STONES {}   LEVEL {}",
                self.score,
                self.lives,
                self.stones.floor() as u32,
                self.level.number
            ),
            (8.0 * s, 8.0 * s),
            s * 2.0,
            [1.0, 0.95, 0.7, 1.0],
        );
        text.line(
            format!(
                "BEAM THETA {:.2} PHI {:.2} RANGE {:.0} FALLOFF {:.1}   LIGHTING {} (L)",
                beam.theta,
                beam.phi,
                beam.range,
                beam.falloff,
                match self.level.scene.states.lighting_mode {
                    LightingMode::PerVertex => "PER VERTEX",
                    LightingMode::PerPixel => "PER PIXEL",
                }
            ),
            (8.0 * s, 30.0 * s),
            s,
            [0.8, 0.85, 1.0, 1.0],
        );
        text.line(
            "AIM MOUSE/ARROWS  STONE CLICK/SPACE  Q/E A/D R/F T/G BEAM  1/2 LEVEL  P SEA  F3 FPS  F12 SHOT",
            (8.0 * s, size.1 as f32 - 14.0 * s),
            s,
            [0.7, 0.7, 0.75, 1.0],
        );
        if self.game_over {
            text.line(
                format!(
                    "NIGHT OVER - {} BOATS HOME - ENTER TO PLAY AGAIN",
                    self.score
                ),
                (size.0 as f32 * 0.5 - 150.0 * s, size.1 as f32 * 0.45),
                s * 2.0,
                [1.0, 0.5, 0.4, 1.0],
            );
        }
    }
}

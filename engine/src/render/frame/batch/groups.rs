//! Grouping: each object's pipeline group (program and vertex colour streams, which fix
//! its pipeline key) and its rank (the (mesh, texture set) pair's index in first-seen order).

use crate::light::LightKind;
use crate::render::frame::extract::{packed_sources, ExtractedFrame};
use crate::render::frame::texture_sets::Texturing;
use crate::render::shaders::pipelines::PipelineKey;
use crate::render::shaders::Features;
use crate::shader_program::ShaderProgram;
use rustc_hash::FxHashMap;

/// What decides an object's group (and so its pipeline key).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct GroupId {
    /// The program.
    pub program: ShaderProgram,
    /// The mesh has colour1.
    pub color1: bool,
    /// The mesh has colour2.
    pub color2: bool,
    /// The mesh is pre-transformed (`D3DFVF_XYZRHW`).
    pub pretransformed: bool,
    /// Its draw states ([`ExtractedFrame::draws`]).
    pub draw: u32,
    /// Its texture stages' layout and sampling paths.
    pub texturing: Texturing,
    /// It draws with its own shader constants (`ShaderConstants`: an assembly half).
    pub entity_constants: bool,
    /// The mesh is a point list.
    pub points: bool,
    /// It receives shadows (`ShadowFlags`) in a frame with shadow maps.
    pub receives_shadow: bool,
}

/// Makes the pipeline key of a new group from its id and its (specialised) features.
pub(super) type MainKey<'a> = dyn Fn(&GroupId, Features) -> PipelineKey + 'a;

/// What decides an object's rank (its draw within a group): mesh id and texture set.
pub(super) type RankId = (u64, u32);

/// The grouping stage, with its scratch (maps and lists reused across frames).
pub(super) struct Groups {
    /// Group of each group id.
    groups: FxHashMap<GroupId, u32>,
    /// The pipeline key of each group.
    keys: Vec<PipelineKey>,
    /// The group of each pipeline key.
    by_key: FxHashMap<PipelineKey, u32>,
    /// The last lookup: runs of equal groups skip the map.
    last: Option<(GroupId, u32)>,
    /// Packed sources by `has_color1 | has_color2 << 1`, for this frame's states.
    sources: [u32; 4],
    /// The frame's features before the per-mesh ones (colours, sources).
    features: Features,
    /// Rank of each (mesh id, texture set).
    ranks: FxHashMap<RankId, u32>,
    /// Recent (rank id, rank) pairs skip the map (mesh ids start at 1).
    recent: [(RankId, u32); 4],
    /// The rank id of each rank (after [`Groups::finish_frame`]).
    rank_meshes: Vec<RankId>,
}

impl Default for Groups {
    fn default() -> Self {
        Self {
            groups: FxHashMap::default(),
            keys: Vec::new(),
            by_key: FxHashMap::default(),
            last: None,
            sources: [0; 4],
            features: Features::ALL,
            ranks: FxHashMap::default(),
            recent: [((0, 0), 0); 4],
            rank_meshes: Vec::new(),
        }
    }
}

impl Groups {
    /// Starts a frame: no groups or ranks yet; the scene-wide features and the packed
    /// sources of each vertex colour combination under the frame's states.
    pub fn begin_frame(&mut self, frame: &ExtractedFrame) {
        self.groups.clear();
        self.keys.clear();
        self.by_key.clear();
        self.last = None;
        self.ranks.clear();
        self.recent = [((0, 0), 0); 4];
        let states = &frame.states;
        for (i, s) in self.sources.iter_mut().enumerate() {
            *s = packed_sources(states, i & 1 != 0, i & 2 != 0);
        }
        let lights = &frame.lights;
        self.features = Features {
            lit: states.lighting,
            specular: states.specular_enable,
            attenuation: lights.iter().any(|l| l.kind != LightKind::Directional),
            spot: lights.iter().any(|l| l.kind == LightKind::Spot),
            dynamic: false,
            color1: false,
            color2: false,
            sources: 0,
        };
    }

    /// The group of an object of group id `id`, and its packed sources. A new group gets its pipeline key from `main_key`:
    /// fixed function specialised to the mesh's streams and sources when `specialise`,
    /// else every feature.
    pub fn group_of(&mut self, id: GroupId, specialise: bool, main_key: &MainKey) -> (u32, u32) {
        let GroupId {
            program,
            color1: c1,
            color2: c2,
            ..
        } = id;
        let sources = self.sources[c1 as usize | (c2 as usize) << 1];
        if let Some((last, group)) = self.last {
            if last == id {
                return (group, sources);
            }
        }
        let next = self.keys.len() as u32;
        let (keys, by_key) = (&mut self.keys, &mut self.by_key);
        let features = self.features;
        let group = *self.groups.entry(id).or_insert_with(|| {
            let features = if specialise && program == ShaderProgram::FIXED_FUNCTION {
                Features {
                    color1: c1,
                    color2: c2,
                    sources,
                    ..features
                }
            } else {
                Features::ALL
            };
            // group ids with equal keys (an entity's own CULLMODE equal to the scene's,
            // say) are one group: buckets are keyed by pipeline key and mesh
            let key = main_key(&id, features.normalized());
            *by_key.entry(key).or_insert_with(|| {
                keys.push(key);
                next
            })
        });
        self.last = Some((id, group));
        (group, sources)
    }

    /// The rank of this (mesh id, texture set) (the next rank when new).
    pub fn rank_of(&mut self, mesh: RankId) -> u32 {
        if let Some((_, rank)) = self.recent.iter().find(|(id, _)| *id == mesh) {
            return *rank;
        }
        let next = self.ranks.len() as u32;
        let rank = *self.ranks.entry(mesh).or_insert(next);
        self.recent.rotate_right(1);
        self.recent[0] = (mesh, rank);
        rank
    }

    /// Ends the frame's lookups: fills the mesh id of each rank.
    pub fn finish_frame(&mut self) {
        self.rank_meshes.clear();
        self.rank_meshes.resize(self.ranks.len(), (0, 0));
        for (&mesh, &rank) in &self.ranks {
            self.rank_meshes[rank as usize] = mesh;
        }
    }

    /// The pipeline key of each group.
    pub fn keys(&self) -> &[PipelineKey] {
        &self.keys
    }

    /// The (mesh id, texture set) of each rank.
    pub fn rank_meshes(&self) -> &[RankId] {
        &self.rank_meshes
    }
}

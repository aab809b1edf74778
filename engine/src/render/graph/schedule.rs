//! Culling and ordering: which passes a frame's outputs need, and in what order they run.
//!
//! Needed: the writers of the requested versions, then, transitively, the writers of every
//! version a needed pass reads. Everything else is culled, with the transient targets only
//! culled passes touch (they are never allocated).
//!
//! Order: a depth-first walk from the outputs that emits a pass after its predecessors:
//! the writers of what it reads (read after write), the needed writer of the version before
//! each one it writes (write after write) and the needed passes that read that earlier
//! version (write after read: every version lives in one texture). Predecessors are
//! visited in the order the pass declared them, so the order follows the dependencies, not
//! the declaration; because only a resource's latest version can be written, the edges
//! always point from earlier to later versions and the walk cannot meet a cycle.

use std::fmt::Write as _;

use rustc_hash::{FxHashMap, FxHashSet};

use super::{GraphError, RenderGraph, Resource};

/// The compiled form of a graph for some outputs.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Schedule {
    /// Pass indices (declaration order numbers) in the order they run.
    pub order: Vec<usize>,
    /// Pass indices that do not run.
    pub culled: Vec<usize>,
    /// Resource indices the scheduled passes use (only these are allocated).
    pub resources: Vec<u32>,
}

fn writer_of(
    graph: &RenderGraph<'_>,
    r: Resource,
    pass: &'static str,
) -> Result<Option<usize>, GraphError> {
    let (id, v) = r.key();
    let node = graph
        .resources
        .get(id as usize)
        .ok_or(GraphError::ForeignHandle { pass })?;
    match node.writers.get(v as usize) {
        Some(Some(p)) => Ok(Some(*p)),
        Some(None) if node.imported() => Ok(None),
        _ => Err(GraphError::UnwrittenRead {
            pass,
            resource: node.name,
            version: v,
        }),
    }
}

/// See the module documentation.
pub(super) fn compile(
    graph: &RenderGraph<'_>,
    outputs: &[Resource],
) -> Result<Schedule, GraphError> {
    let (needed, roots) = needed_passes(graph, outputs)?;
    let order = order_passes(graph, &needed, roots);
    let culled = (0..graph.passes.len()).filter(|p| !needed[*p]).collect();
    let mut used = FxHashSet::default();
    let mut resources = Vec::new();
    for &p in &order {
        let pass = &graph.passes[p];
        for r in pass.reads.iter().chain(&pass.writes) {
            if used.insert(r.key().0) {
                resources.push(r.key().0);
            }
        }
    }
    resources.sort_unstable();
    Ok(Schedule {
        order,
        culled,
        resources,
    })
}

/// The passes the outputs need (closure over read edges) and the outputs' writers.
fn needed_passes(
    graph: &RenderGraph<'_>,
    outputs: &[Resource],
) -> Result<(Vec<bool>, Vec<usize>), GraphError> {
    let mut needed = vec![false; graph.passes.len()];
    let mut roots = Vec::new();
    let mut stack = Vec::new();
    for &o in outputs {
        if let Some(p) = writer_of(graph, o, "output")? {
            roots.push(p);
            stack.push(p);
        }
    }
    while let Some(p) = stack.pop() {
        if std::mem::replace(&mut needed[p], true) {
            continue;
        }
        for &r in &graph.passes[p].reads {
            if let Some(w) = writer_of(graph, r, graph.passes[p].name)? {
                stack.push(w);
            }
        }
    }
    Ok((needed, roots))
}

/// Depth-first post-order of the needed passes from `roots` (see the module doc).
fn order_passes(graph: &RenderGraph<'_>, needed: &[bool], roots: Vec<usize>) -> Vec<usize> {
    // readers of each version, among needed passes
    let mut readers: FxHashMap<(u32, u32), Vec<usize>> = FxHashMap::default();
    for (p, pass) in graph.passes.iter().enumerate().filter(|(p, _)| needed[*p]) {
        for r in &pass.reads {
            readers.entry(r.key()).or_default().push(p);
        }
    }
    let predecessors = |p: usize| -> Vec<usize> {
        let pass = &graph.passes[p];
        let mut out: Vec<usize> = pass
            .reads
            .iter()
            .filter_map(|&r| writer_of(graph, r, pass.name).ok().flatten())
            .collect();
        for w in &pass.writes {
            let (id, v) = w.key();
            let earlier = (id, v - 1);
            if let Some(Some(prev)) = graph.resources[id as usize].writers.get(v as usize - 1) {
                out.push(*prev);
            }
            out.extend(readers.get(&earlier).into_iter().flatten().copied());
        }
        out.retain(|&q| q != p && needed[q]);
        out
    };
    // depth-first post-order from the outputs
    let mut order = Vec::new();
    let mut done = vec![false; graph.passes.len()];
    for root in roots {
        let mut walk: Vec<(usize, bool)> = vec![(root, false)];
        while let Some((p, expanded)) = walk.pop() {
            if done[p] {
                continue;
            }
            if expanded {
                done[p] = true;
                order.push(p);
                continue;
            }
            walk.push((p, true));
            for q in predecessors(p).into_iter().rev() {
                if !done[q] {
                    walk.push((q, false));
                }
            }
        }
    }
    order
}

fn name_of(graph: &RenderGraph<'_>, r: &Resource) -> String {
    let (id, v) = r.key();
    format!("{}@{v}", graph.resources[id as usize].name)
}

/// The text of [`RenderGraph::dump`].
pub(super) fn describe(graph: &RenderGraph<'_>, s: &Schedule, outputs: &[Resource]) -> String {
    let mut out = String::from("passes (declared):\n");
    let list = |rs: &[Resource]| {
        rs.iter()
            .map(|r| name_of(graph, r))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (p, pass) in graph.passes.iter().enumerate() {
        let state = match s.order.iter().position(|&q| q == p) {
            Some(i) => format!("runs {}", i + 1),
            None => "culled".into(),
        };
        let _ = writeln!(
            out,
            "  {p}: {} reads [{}] writes [{}] -> {state}",
            pass.name,
            list(&pass.reads),
            list(&pass.writes)
        );
    }
    out.push_str("resources:\n");
    for (id, node) in graph.resources.iter().enumerate() {
        let used = if s.resources.contains(&(id as u32)) {
            "used"
        } else {
            "culled"
        };
        let _ = writeln!(
            out,
            "  {}: {}, versions 0..={}, {used}",
            node.name,
            node.describe(),
            node.latest()
        );
    }
    let names: Vec<&str> = s.order.iter().map(|&p| graph.passes[p].name).collect();
    let _ = writeln!(out, "order: {}", names.join(" -> "));
    let _ = writeln!(out, "outputs: {}", list(outputs));
    out
}

#[cfg(test)]
mod tests {
    use crate::render::graph::{GraphError, RenderGraph, Resource};
    use crate::render::resources::targets::TargetDesc;

    fn desc(name: &'static str) -> TargetDesc {
        TargetDesc {
            name,
            width: 4,
            height: 4,
            format: wgpu::TextureFormat::Rgba8Unorm,
        }
    }

    fn names(g: &RenderGraph<'_>, order: &[usize]) -> Vec<&'static str> {
        order.iter().map(|&p| g.passes[p].name).collect()
    }

    #[test]
    fn order_follows_dependencies_not_declaration() {
        let mut g = RenderGraph::new();
        let (a, b, c) = (
            g.create_texture(desc("a")),
            g.create_texture(desc("b")),
            g.create_texture(desc("c")),
        );
        let a1 = g.add_pass("make_a").write(a);
        let b1 = g.add_pass("make_b").write(b);
        let mut combine = g.add_pass("combine");
        combine.read(b1).read(a1);
        let c1 = combine.write(c);
        let s = g.compile(&[c1.into()]).unwrap();
        // b is read first, so its writer runs first, though declared second
        assert_eq!(names(&g, &s.order), ["make_b", "make_a", "combine"]);
    }

    #[test]
    fn versions_order_two_writers_of_one_target() {
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let image = g.create_texture(desc("image"));
        let c1 = g.add_pass("main").write(color);
        let c2 = g.add_pass("overlay").modify(c1);
        let mut rb = g.add_pass("readback");
        rb.read(c2);
        let img = rb.write(image);
        let s = g.compile(&[img.into()]).unwrap();
        assert_eq!(names(&g, &s.order), ["main", "overlay", "readback"]);
        // a pass that reads the version the overlay overwrites runs before the overlay
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let copy = g.create_texture(desc("copy"));
        let c1 = g.add_pass("main").write(color);
        let c2 = g.add_pass("overlay").modify(c1);
        let mut snap = g.add_pass("snapshot");
        snap.read(c1);
        let k = snap.write(copy);
        let s = g.compile(&[c2.into(), k.into()]).unwrap();
        assert_eq!(names(&g, &s.order), ["main", "snapshot", "overlay"]);
    }

    #[test]
    fn an_unread_pass_and_its_resources_are_culled() {
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let depth = g.create_texture(desc("depth"));
        let debug = g.create_texture(desc("debug_view"));
        let mut main = g.add_pass("main");
        let c1 = main.write(color);
        let d1 = main.write(depth);
        let mut dbg = g.add_pass("depth_debug");
        dbg.read(d1);
        dbg.write(debug);
        let s = g.compile(&[c1.into()]).unwrap();
        assert_eq!(names(&g, &s.order), ["main"]);
        assert_eq!(s.culled, [1]);
        assert_eq!(s.resources, [0, 1], "debug_view is never allocated");
        let dump = g.dump(&[c1.into()]).unwrap();
        assert!(
            dump.contains("depth_debug reads [depth@1] writes [debug_view@1] -> culled"),
            "{dump}"
        );
        assert!(
            dump.contains("debug_view: transient 4x4 Rgba8Unorm, versions 0..=1, culled"),
            "{dump}"
        );
        assert!(dump.contains("order: main\n"), "{dump}");
    }

    #[test]
    fn bad_graphs_are_clear_errors() {
        // reading a created texture nobody wrote
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let image = g.create_texture(desc("image"));
        let mut rb = g.add_pass("readback");
        rb.read(color);
        let img = rb.write(image);
        let e = g.compile(&[img.into()]).unwrap_err();
        assert_eq!(
            e,
            GraphError::UnwrittenRead {
                pass: "readback",
                resource: "color",
                version: 0
            }
        );
        assert!(e.to_string().contains("`readback` reads `color` version 0"));
        // asking for a version nobody writes
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let e = g.compile(&[Resource::Texture(color)]).unwrap_err();
        assert!(matches!(
            e,
            GraphError::UnwrittenRead { pass: "output", .. }
        ));
        // writing an old version (forking history) is refused: no cycles, no lost writes
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let c1 = g.add_pass("main").write(color);
        g.add_pass("other").write(color);
        let e = g.compile(&[c1.into()]).unwrap_err();
        assert_eq!(
            e,
            GraphError::StaleWrite {
                pass: "other",
                resource: "color",
                version: 0,
                latest: 1
            }
        );
        // a handle of another graph
        let mut other = RenderGraph::new();
        let _ = other.create_texture(desc("x"));
        let foreign = other.create_texture(desc("y"));
        let mut g = RenderGraph::new();
        g.add_pass("p").read(foreign);
        assert!(matches!(
            g.compile(&[]),
            Err(GraphError::ForeignHandle { pass: "p" })
        ));
    }

    #[test]
    fn an_output_asked_twice_runs_its_pass_once() {
        let mut g = RenderGraph::new();
        let color = g.create_texture(desc("color"));
        let c1 = g.add_pass("main").write(color);
        let s = g.compile(&[c1.into(), c1.into()]).unwrap();
        assert_eq!(s.order, [0], "an output asked twice runs its pass once");
    }
}

//! A small render graph: passes declare the resources they read and write; a pass whose
//! writes nobody needs is culled; passes run in declaration order.

use std::collections::HashSet;

/// Names a graph resource (a texture, a readback buffer ...).
pub type ResourceId = &'static str;

/// What a pass reads and writes.
#[derive(Clone, Debug)]
pub struct PassDesc {
    /// Pass name, for schedules and labels.
    pub name: &'static str,
    /// Resources the pass reads.
    pub reads: Vec<ResourceId>,
    /// Resources the pass writes.
    pub writes: Vec<ResourceId>,
}

/// Why a graph cannot run.
#[derive(Debug, PartialEq, Eq, thiserror::Error)]
pub enum GraphError {
    /// A pass reads a resource no earlier pass writes and that was not imported.
    #[error("pass `{pass}` reads `{resource}`, which no earlier pass writes")]
    UnwrittenRead {
        /// The reading pass.
        pass: &'static str,
        /// The resource.
        resource: ResourceId,
    },
    /// An output was asked for that no pass writes.
    #[error("no pass writes the requested output `{0}`")]
    UnknownOutput(ResourceId),
}

/// The code that records one pass.
type Record<'a, C> = Box<dyn FnOnce(&mut C) + 'a>;

/// A render graph over a context `C` (e.g. a `wgpu::CommandEncoder`).
pub struct RenderGraph<'a, C> {
    passes: Vec<(PassDesc, Record<'a, C>)>,
    imported: HashSet<ResourceId>,
}

impl<'a, C> RenderGraph<'a, C> {
    /// An empty graph.
    pub fn new() -> Self {
        Self {
            passes: Vec::new(),
            imported: HashSet::new(),
        }
    }

    /// Declares a resource that exists before the graph runs (e.g. a swapchain image).
    pub fn import(&mut self, resource: ResourceId) {
        self.imported.insert(resource);
    }

    /// Adds a pass with its declared reads and writes and the code that records it.
    pub fn add_pass(&mut self, desc: PassDesc, record: impl FnOnce(&mut C) + 'a) {
        self.passes.push((desc, Box::new(record)));
    }

    /// The passes that must run to produce `outputs`, in order (indices into the graph).
    pub fn schedule(&self, outputs: &[ResourceId]) -> Result<Vec<usize>, GraphError> {
        let mut written: HashSet<ResourceId> = self.imported.clone();
        for (desc, _) in &self.passes {
            for r in &desc.reads {
                if !written.contains(r) {
                    return Err(GraphError::UnwrittenRead {
                        pass: desc.name,
                        resource: r,
                    });
                }
            }
            written.extend(desc.writes.iter().copied());
        }
        if let Some(missing) = outputs.iter().find(|o| !written.contains(*o)) {
            return Err(GraphError::UnknownOutput(missing));
        }
        let mut needed: HashSet<ResourceId> = outputs.iter().copied().collect();
        let mut keep = Vec::new();
        for (i, (desc, _)) in self.passes.iter().enumerate().rev() {
            if desc.writes.iter().any(|w| needed.contains(w)) {
                keep.push(i);
                needed.extend(desc.reads.iter().copied());
            }
        }
        keep.reverse();
        Ok(keep)
    }

    /// Runs the passes needed for `outputs` and returns the names of those that ran.
    pub fn execute(
        self,
        ctx: &mut C,
        outputs: &[ResourceId],
    ) -> Result<Vec<&'static str>, GraphError> {
        let order = self.schedule(outputs)?;
        let mut ran = Vec::with_capacity(order.len());
        let mut order = order.into_iter().peekable();
        for (i, (desc, record)) in self.passes.into_iter().enumerate() {
            if order.peek() == Some(&i) {
                order.next();
                record(ctx);
                ran.push(desc.name);
            }
        }
        Ok(ran)
    }
}

impl<C> Default for RenderGraph<'_, C> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pass(name: &'static str, reads: &[ResourceId], writes: &[ResourceId]) -> PassDesc {
        PassDesc {
            name,
            reads: reads.to_vec(),
            writes: writes.to_vec(),
        }
    }

    #[test]
    fn pass_only_a_debug_view_reads_is_culled() {
        let mut log = Vec::new();
        let mut g: RenderGraph<Vec<&str>> = RenderGraph::new();
        g.add_pass(pass("main", &[], &["color", "depth"]), |l| l.push("main"));
        g.add_pass(pass("depth_debug", &["depth"], &["debug_view"]), |l| {
            l.push("depth_debug")
        });
        g.add_pass(pass("readback", &["color"], &["image"]), |l| {
            l.push("readback")
        });
        let ran = g.execute(&mut log, &["image"]).unwrap();
        assert_eq!(ran, vec!["main", "readback"]);
        assert_eq!(log, vec!["main", "readback"]);
    }

    #[test]
    fn debug_pass_runs_when_its_output_is_wanted() {
        let mut g: RenderGraph<()> = RenderGraph::new();
        g.add_pass(pass("main", &[], &["color", "depth"]), |_| {});
        g.add_pass(pass("depth_debug", &["depth"], &["debug_view"]), |_| {});
        g.add_pass(pass("readback", &["color"], &["image"]), |_| {});
        assert_eq!(g.schedule(&["debug_view"]).unwrap(), vec![0, 1]);
        assert_eq!(g.schedule(&["image", "debug_view"]).unwrap(), vec![0, 1, 2]);
    }

    #[test]
    fn reading_an_unwritten_resource_is_an_error() {
        let mut g: RenderGraph<()> = RenderGraph::new();
        g.add_pass(pass("readback", &["color"], &["image"]), |_| {});
        assert_eq!(
            g.schedule(&["image"]),
            Err(GraphError::UnwrittenRead {
                pass: "readback",
                resource: "color"
            })
        );
        let mut g: RenderGraph<()> = RenderGraph::new();
        g.import("color");
        g.add_pass(pass("readback", &["color"], &["image"]), |_| {});
        assert_eq!(g.schedule(&["image"]).unwrap(), vec![0]);
        assert_eq!(
            g.schedule(&["nothing"]),
            Err(GraphError::UnknownOutput("nothing"))
        );
    }
}

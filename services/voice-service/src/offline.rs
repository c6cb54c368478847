//! The NLU's grammar and parser built here from a KB folder and a task folder — the same
//! functions the NLU service runs — so the bench and the tests need no mesh.

use std::path::Path;

use skillmesh_nlu::model::{Model, Parse};
use skillmesh_nlu::Lang;

/// The English JSGF grammar and a trained NLU model for `kb_dir` + `tasks_dir`.
pub fn nlu_for(kb_dir: &Path, tasks_dir: &Path) -> anyhow::Result<(String, Model)> {
    let kb = skillmesh_ontology::fs::load_dir(kb_dir).map_err(|errs| {
        anyhow::anyhow!(
            "KB {} does not load:\n{}",
            kb_dir.display(),
            errs.iter()
                .map(|e| e.to_string())
                .collect::<Vec<_>>()
                .join("\n")
        )
    })?;
    let lib = skillmesh_taskmodel::TaskLibrary::load_dir(tasks_dir)
        .map_err(|p| anyhow::anyhow!("tasks {} do not load:\n{p}", tasks_dir.display()))?;
    let spec = skillmesh_world::corpus_spec(&lib, &kb);
    let jsgf = skillmesh_nlu::export::jsgf(&spec, Lang::En)
        .map_err(|e| anyhow::anyhow!("grammar export: {e}"))?;
    let model = Model::train(&spec).map_err(|e| anyhow::anyhow!("NLU training: {e}"))?;
    Ok((jsgf, model))
}

fn meaning(p: &Parse) -> (String, Vec<(String, String)>) {
    let mut slots: Vec<(String, String)> = p
        .entities
        .iter()
        .filter_map(|e| Some((e.slot.clone()?, e.value.clone())))
        .collect();
    slots.sort();
    (p.intent.clone(), slots)
}

/// Do two sentences mean the same command to the NLU (same intent, same slot values)?
pub fn same_command(model: &Model, reference: &str, hypothesis: &str) -> bool {
    meaning(&model.parse(reference, Some(Lang::En)))
        == meaning(&model.parse(hypothesis, Some(Lang::En)))
}

"""The study's archive: reports/<study>/ becomes an RO-Crate 1.1 (ro-crate-metadata.json: the
root dataset, the engine and the analysis tool as SoftwareApplications, a CreateAction per
run simulation and per run analysis with inputs, outputs and times) holding the report,
figures, tables, configs and provenance records, with a SHA256SUMS file (`sha256sum -c`
format); reports/<study>.tar.gz holds that directory."""


import json
import os
import shutil
import tarfile

from chutewave_workflow import cwflow

CONTEXT = "https://w3id.org/ro/crate/1.1/context"
PROFILE = "https://w3id.org/ro/crate/1.1"
FORMATS = {".png": "image/png", ".gif": "image/gif", ".pdf": "application/pdf", ".csv": "text/csv", ".json": "application/json",
           ".yaml": "application/yaml", ".html": "text/html", ".h5": "application/x-hdf5", ".log": "text/plain",
           ".tsv": "text/tab-separated-values"}
DATA_DIRS = ("figures", "tables", "configs", "runs")


def _copy(src, crate_dir, rel) -> str:
    dst = os.path.join(crate_dir, rel)
    os.makedirs(os.path.dirname(dst), exist_ok=True)
    shutil.copy2(src, dst)
    return rel


def _file_entity(crate_dir, rel, **extra) -> dict:
    path = os.path.join(crate_dir, rel)
    ent = {"@id": rel, "@type": "File", "name": os.path.basename(rel), "contentSize": str(os.path.getsize(path)),
           "sha256": cwflow.sha256_file(path)}
    fmt = FORMATS.get(os.path.splitext(rel)[1])
    if fmt:
        ent["encodingFormat"] = fmt
    ent.update(extra)
    return ent


def _software(sid, name, binary, version) -> dict:
    text = version.get("text", "")
    first = text.splitlines()[0] if text else "unknown"
    return {"@id": sid, "@type": "SoftwareApplication", "name": name, "softwareVersion": version.get("version", first),
            "description": text, "sha256": cwflow.sha256_file(binary)}


def build_crate(study_cfg, crate_dir, report_html, study_yaml, analysis_yaml, configfiles, tables, figures,
                runs, run_configs, provenance, metrics, chute, analyze) -> dict:
    """Copies the study's records into crate_dir and writes its ro-crate-metadata.json."""
    study = study_cfg["study"]
    for d in DATA_DIRS:
        shutil.rmtree(os.path.join(crate_dir, d), ignore_errors=True)
    parts = [os.path.relpath(report_html, crate_dir)]
    entities = [_file_entity(crate_dir, parts[0], name="report")]
    for f in [*figures, *tables]:
        rel = _copy(f, crate_dir, os.path.join(os.path.basename(os.path.dirname(f)), os.path.basename(f)))
        parts.append(rel)
        entities.append(_file_entity(crate_dir, rel))
    for f in [*configfiles, study_yaml, analysis_yaml]:
        rel = _copy(f, crate_dir, os.path.join("configs", os.path.basename(f)))
        parts.append(rel)
        entities.append(_file_entity(crate_dir, rel))
    chute_v = cwflow.binary_version(chute)
    analyze_v = cwflow.binary_version(analyze)
    actions = []
    for (walls, phi, seed), cfg, prov_file, met in zip(runs, run_configs, provenance, metrics):
        rid = f"{walls}/phi{phi}/seed{seed}"
        rels = {}
        # an unresolved run's record is its unresolved.json (in place of metrics.json): same name in the crate
        for name, src in (("config.yaml", cfg), ("provenance.json", prov_file), ("metrics.json", met)):
            rels[name] = _copy(src, crate_dir, os.path.join("runs", rid, os.path.basename(src) if name == "metrics.json" else name))
            parts.append(rels[name])
            entities.append(_file_entity(crate_dir, rels[name]))
        with open(prov_file) as f:
            prov = json.load(f)
        if prov.get("outcome") == "unresolved":  # no run.h5: the simulation's result is its outcome record
            actions.append({"@id": f"#simulate:{rid}", "@type": "CreateAction", "name": f"simulate {cwflow.run_label(walls, phi, seed)}",
                            "instrument": {"@id": "#chute"}, "object": [{"@id": rels["config.yaml"]}],
                            "result": [{"@id": rels["metrics.json"]}, {"@id": rels["provenance.json"]}],
                            "actionStatus": "FailedActionStatus", "endTime": prov.get("workflow", {}).get("recorded"),
                            "description": "unresolved: the engine's numerical guard stopped the run (see unresolved.json)"})
            continue
        h5 = prov["outputs"][0]
        # run.h5 stays in results/ (it can be large); the crate describes it by its hash.
        h5_id = f"#run.h5:{rid}"
        entities.append({"@id": h5_id, "@type": "File", "name": "run.h5", "encodingFormat": FORMATS[".h5"],
                         "description": f"run data, kept at {h5['path']}, not included in this archive",
                         "contentSize": str(h5["bytes"]), "sha256": h5["sha256"]})
        actions.append({"@id": f"#simulate:{rid}", "@type": "CreateAction", "name": f"simulate {cwflow.run_label(walls, phi, seed)}",
                        "instrument": {"@id": "#chute"}, "object": [{"@id": rels["config.yaml"]}],
                        "result": [{"@id": h5_id}, {"@id": rels["provenance.json"]}],
                        "startTime": prov.get("started") or prov.get("created"),
                        "endTime": prov.get("finished") or prov.get("created"),
                        "description": f"N = {prov.get('n_particles')}, phi reached = {prov.get('phi_actual')}, "
                                       f"{prov.get('threads')} thread(s) on {prov.get('host')}, wall time {prov.get('wall_time_s')} s"})
        actions.append({"@id": f"#analyse:{rid}", "@type": "CreateAction", "name": f"spectrum and classify {cwflow.run_label(walls, phi, seed)}",
                        "instrument": {"@id": "#chute-analyze"},
                        "object": [{"@id": h5_id}, {"@id": os.path.join("configs", os.path.basename(analysis_yaml))}],
                        "result": [{"@id": rels["metrics.json"]}],
                        "endTime": cwflow.iso_mtime(met)})
    root = {"@id": "./", "@type": "Dataset", "name": f"chutewave study {study}",
            "description": study_cfg.get("description") or f"chutewave parameter study {study}",
            "datePublished": cwflow.now_iso(), "license": {"@id": "#license"},
            "hasPart": [{"@id": p} for p in [*parts, "SHA256SUMS"]], "mentions": [{"@id": a["@id"]} for a in actions],
            "about": {"@id": "#chute"}}
    graph = [
        {"@id": "ro-crate-metadata.json", "@type": "CreativeWork", "conformsTo": {"@id": PROFILE}, "about": {"@id": "./"}},
        root,
        {"@id": "#license", "@type": "CreativeWork", "name": "see the chutewave repository's license"},
        _software("#chute", "chute (chutewave DEM engine)", chute, chute_v),
        _software("#chute-analyze", "chute-analyze (chutewave analysis)", analyze, analyze_v),
        *entities,
        {"@id": "SHA256SUMS", "@type": "File", "name": "SHA256SUMS", "encodingFormat": "text/plain",
         "description": "sha256 of every other file of this directory (sha256sum -c SHA256SUMS)"},
        *actions,
    ]
    crate = {"@context": CONTEXT, "@graph": graph}
    cwflow.write_json_atomic(os.path.join(crate_dir, "ro-crate-metadata.json"), crate)
    return crate


def write_sums(crate_dir, out) -> list[str]:
    """SHA256SUMS of every file in the crate but itself, `sha256sum -c` format, sorted."""
    lines = []
    for d, subdirs, files in os.walk(crate_dir):
        subdirs.sort()
        for f in sorted(files):
            rel = os.path.relpath(os.path.join(d, f), crate_dir)
            if rel == "SHA256SUMS" or f.startswith("."):
                continue
            lines.append(f"{cwflow.sha256_file(os.path.join(d, f))}  {rel}")
    lines.sort(key=lambda s: s.split("  ", 1)[1])
    cwflow.write_text_atomic(out, "\n".join(lines) + "\n")
    return lines


def write_tar(crate_dir, out) -> None:
    name = os.path.basename(os.path.normpath(crate_dir))
    with cwflow.atomic_path(out) as tmp:
        with tarfile.open(tmp, "w:gz") as tar:
            tar.add(crate_dir, arcname=name, filter=lambda ti: None if os.path.basename(ti.name).startswith(".") else ti)


def archive(crate_json, sums, tar, **kwargs) -> dict:
    crate_dir = os.path.dirname(crate_json)
    crate = build_crate(crate_dir=crate_dir, **kwargs)
    write_sums(crate_dir, sums)
    write_tar(crate_dir, tar)
    return crate

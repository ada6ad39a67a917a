"""The branch rules' records (workflows/rules/branches.smk), one function per rule: a branch's
plan.json (its links), its chain.json (each link's record) and tables/branches.csv."""


import branches
import cwflow


def branch_plan(links_json: str, out: str) -> str:
    cwflow.write_text_atomic(out, links_json + "\n")
    return f"wrote {out}"


def branch_chain(links: list[dict], results: list[str], out: str) -> str:
    cwflow.write_json_atomic(out, branches.chain_record(links, results))
    return f"wrote {out}"


def branches_table(chains: list[str], out: str, d: float) -> str:
    branches.branches_table(chains, out, d)
    return f"wrote {out} from {len(chains)} branches"


if __name__ == "__main__":
    sm = snakemake  # noqa: F821 - injected by Snakemake's script directive
    if sm.rule == "branch_plan":
        line = branch_plan(sm.params.links, sm.output[0])
    elif sm.rule == "branch_chain":
        line = branch_chain(sm.params.links, list(sm.input.results), sm.output[0])
    elif sm.rule == "branches_table":
        line = branches_table(list(sm.input.chains), sm.output[0], sm.params.d)
    else:
        raise SystemExit(f"branch_jobs.py: no job for rule {sm.rule!r}")
    with open(sm.log[0], "w") as f:
        print(line, file=f)

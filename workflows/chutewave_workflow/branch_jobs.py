"""The branch rules' records (workflows/rules/branches.smk), one function per rule: a branch's
plan.json (its links), its chain.json (each link's record) and tables/branches.csv."""


from chutewave_workflow import branches
from chutewave_workflow import cwflow


def branch_plan(links_json: str, out: str) -> str:
    cwflow.write_text_atomic(out, links_json + "\n")
    return f"wrote {out}"


def branch_chain(links: list[dict], results: list[str], out: str) -> str:
    cwflow.write_json_atomic(out, branches.chain_record(links, results))
    return f"wrote {out}"


def branches_table(chains: list[str], out: str, d: float) -> str:
    branches.branches_table(chains, out, d)
    return f"wrote {out} from {len(chains)} branches"

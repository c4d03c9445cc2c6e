"""Judge a CommonRoad solution with the official checker (commonroad-drivability-checker).

Usage: commonroad_check.py SCENARIO.xml SOLUTION.xml, or with no arguments a JSON object
{"scenario": path, "solution": path} on stdin (as the Rust tests call it).
Prints one JSON line: {"valid": bool, "error": str|null, "cost": float|null}; exit 0 either way.
"""
import json
import sys
import warnings

warnings.filterwarnings("ignore")

from commonroad.common.file_reader import CommonRoadFileReader  # noqa: E402
from commonroad.common.solution import CommonRoadSolutionReader  # noqa: E402
from commonroad_dc.feasibility.solution_checker import valid_solution  # noqa: E402


def main() -> None:
    if len(sys.argv) == 3:
        scenario_path, solution_path = sys.argv[1], sys.argv[2]
    else:
        req = json.loads(sys.stdin.read())
        scenario_path, solution_path = req["scenario"], req["solution"]
    scenario, problems = CommonRoadFileReader(scenario_path).open()
    solution = CommonRoadSolutionReader.open(solution_path)
    out = {"valid": False, "error": None, "cost": None}
    try:
        out["valid"] = bool(valid_solution(scenario, problems, solution)[0])
    except Exception as e:  # the checker raises on the first failing sub-check
        out["error"] = f"{type(e).__name__}: {e}".splitlines()[0][:300]
    if out["valid"]:
        try:
            from commonroad_dc.costs.evaluation import CostFunctionEvaluator

            ev = CostFunctionEvaluator.init_from_solution(solution)
            res = ev.evaluate_solution(scenario, problems, solution)
            out["cost"] = float(res.total_costs)
        except Exception as e:
            out["cost_error"] = f"{type(e).__name__}: {e}".splitlines()[0][:300]
    print(json.dumps(out))


if __name__ == "__main__":
    main()

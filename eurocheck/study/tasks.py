"""The pieces of a study's work, one per case and train, and the content key of each.

One task is one train's whole speed sweep of one case: the sweep refines the speeds around its
own resonance peaks (analysis._refinement_speeds), which a block of speeds alone cannot do, and
the checks judge the whole sweep. A TTBI task's crossings (one per speed and realisation) run on
the cluster as Dask tasks of their own (eurocheck.study.engine), and the task assembles them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from eurocheck import __version__
from eurocheck.checks import selection
from eurocheck.config.loader import Case
from eurocheck.study.cases import StudyCase

#: Bump when what a task stores changes without a new eurocheck version (old results then recompute).
STORE_FORMAT = 6  # 6: a measured profile is tapered at both ends of its file (vertical model); 5: irregularity profiles summed in blocks (last bits); 4: the 3D TTBI runs line.radius, phi_dyn NaN where no crossing loaded the deck


@dataclass(frozen=True)
class Task:
    key: str  # sha256 of everything the task's rows depend on
    case_index: int
    train_index: int
    train: str
    case: Case  # the case with this one train (and its vehicle for the TTBI)
    #: sha256 of what the analysis depends on (the key without the rules): tasks that share it
    #: differ only in how they are judged, and share one analysis ("" : never shared)
    analysis_key: str = ""


def tasks(cases: list[StudyCase]) -> list[Task]:
    """Every task of the study, case by case, train by train."""
    found = []
    for study_case in cases:
        case = study_case.case
        files = read_files(case)
        for k, train in enumerate(case.trains):
            single = dataclasses.replace(case, trains=(train,), vehicles=(case.vehicles[k],) if case.vehicles else ())
            key = task_key(study_case.table, files, k, train.name)
            found.append(Task(key, study_case.index, k, train.name, single, analysis_key(study_case.table, case, k, train.name)))
    return found


def read_files(case: Case) -> dict[str, list[str]]:
    """Name and SHA-256 of every side file of the case (modes, trains, profile, user rules) and
    of every rule file it is judged by."""
    return {
        "side_files": sorted(_digest(p) for p in _side_files(case)),
        "rule_files": sorted(_digest(Path(rs.file)) for rs in selection.select(case)),
    }


def task_key(table: dict, files: dict[str, list[str]], train_index: int, train: str) -> str:
    """The task's key: its bridge table (canonical JSON), the bytes of every side file and rule
    file it reads (`read_files`), eurocheck's version and the train. Paths are left out, so a
    moved study folder keeps its results; a changed byte in any of these gives a new key."""
    content = {"format": STORE_FORMAT, "eurocheck": __version__, "table": table, **files, "train": [train_index, train]}
    text = json.dumps(content, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def analysis_key(table: dict, case: Case, train_index: int, train: str) -> str:
    """The key of the task's analysis: as `task_key` without the [rules] table and the rule
    files, which only judge the analysis (compare.by_rule_sets judges one analysis by several sets)."""
    rule_files = {(case.path.parent / name).resolve() for name in case.rules.files}
    side = sorted(_digest(p) for p in _side_files(case) if Path(p).resolve() not in rule_files)
    unjudged = {k: v for k, v in table.items() if k != "rules"}
    content = {"format": STORE_FORMAT, "eurocheck": __version__, "table": unjudged, "side_files": side, "train": [train_index, train]}
    return hashlib.sha256(json.dumps(content, sort_keys=True, default=str, separators=(",", ":")).encode("utf-8")).hexdigest()


def _side_files(case: Case) -> list[Path]:
    """The files the case reads besides its bridge file (modes, trains, profile, user rules)."""
    own = case.path.resolve()
    return [p for p in case.input_files if Path(p).resolve() != own]


def _digest(path: Path) -> str:
    return f"{path.name}:{hashlib.sha256(Path(path).read_bytes()).hexdigest()}"

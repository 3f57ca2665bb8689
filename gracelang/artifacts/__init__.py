"""What a run leaves on disk: the staged run folder, report.json, the grasp files, report.html and
the pictures. Every job writes through these, so every run folder has one layout."""

from gracelang.artifacts.folder import RunFolder, new_run_folder
from gracelang.artifacts.run_report import ExecutedGrasp, RunReport

__all__ = ["ExecutedGrasp", "RunFolder", "RunReport", "new_run_folder"]

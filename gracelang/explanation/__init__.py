"""What a run's results say, in words and tables: the summary printed at the end of a run, why
the best grasp gives up a level, why nothing is feasible, how two hierarchies' grasps differ,
another tool's grasps ranked. Reads results; runs nothing."""

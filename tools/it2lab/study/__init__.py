"""Many runs and their statistics: the experiment sweep and its summary
(sweep, engines), statistics (stats), the zero-shot study, the curriculum,
the type-2 study, learning speed, map generation, the shortest-path
planner, the map check and the paper's figures. Standard library only,
except figures, type2 and learning_speed (the paper extra)."""

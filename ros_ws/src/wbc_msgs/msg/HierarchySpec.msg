# A whole task hierarchy: ordered levels, highest priority first.
string name
string projector_type       # "successive_static", "successive_dynamic", "augmented_dynamic", ...
                            # or "multi_level_compliance" (Sec. 5.2)
LevelSpec[] levels

# Introspection of a (possibly nested) state machine: enough to draw it and show the active state.
Header header
string name                     # machine name
string[] states                 # full state paths, e.g. "HARVEST/PICK"
string[] transition_from        # parallel arrays: one entry per transition
string[] transition_outcome
string[] transition_to
string active_state             # full path of the active leaf state

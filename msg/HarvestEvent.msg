# One event of the harvest task, published by the harvest node on harvest/events as it happens
# (every pick attempt and its outcome, skipped bolls, warnings, faults, operator commands).
uint8 TRANSITION=0
uint8 BOLL_DETECTED=1
uint8 PICK_STARTED=2
uint8 PICK_CONFIRMED=3          # a boll counted picked (hose count, or frames when hose_sensor: false)
uint8 PICK_FAILED=4             # an attempt that did not pick (retry, given up, dropped, uncertain: see text)
uint8 BOLL_SKIPPED=5            # a boll the task will not attempt (out of reach, behind, ...)
uint8 FAULT=6
uint8 COMMAND=7                 # an operator command accepted or refused
uint8 WARNING=8                 # something the operator should check (e.g. a silent hose sensor)

Header header
uint8 type
string type_name                # "pick started", "pick confirmed", ...
uint32 boll_id                  # tracker id of the boll (0 = none)
string text                     # human-readable detail

# Usability studies (issue 16; dissertation ch. 5): the study file and its success conditions,
# the scripted participant of the simulated rig, sessions and their timeline, the statistics
# report. On hal/, runtime/core/, behavior/ and interaction/ (tests/include_rules).

# Ground truth of every boll in the simulated field (simulator only).
Header header                   # frame_id: map
BollTruth[] bolls

"""Boll detector training helpers: a darknet-layout network in torch, darknet export, data
loading with letterboxing and augmentation, the YOLOv3 loss and detection metrics.

Used by scripts/train_detector.py and test/python/test_darknet_export.py (run with
/usr/bin/python3: Debian's python3-torch, python3-opencv, python3-numpy).
"""

"""Binarised RTM (``BMTR`` v3, v4, v5): reading it (:mod:`.reader`), turning it into the
plain model (:mod:`.codec`), LZO1X (:mod:`.lzo`) and writing it (:mod:`.writer`)."""

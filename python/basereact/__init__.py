"""basereact's Python side: the report generators (basereact.reports).

Pure Python: importing basereact loads nothing compiled (a later binding adds basereact._core).
"""

"""Markdown tables for the workflow's reports (the overtopping summary, the study)."""


def table(header, rows, right=()):
    """A Markdown (GitHub) table as a list of lines: ``header`` (cell texts), ``rows``
    (lists of cells, one per column, written with str), the columns whose index is in
    ``right`` aligned right, the others left."""
    width = len(header)
    for row in rows:
        if len(row) != width:
            raise ValueError(f"a row has {len(row)} cells, the header {width}")
    rule = "|" + "|".join("---:" if i in right else "---" for i in range(width)) + "|"
    return (["| " + " | ".join(header) + " |", rule]
            + ["| " + " | ".join(str(c) for c in row) + " |" for row in rows])

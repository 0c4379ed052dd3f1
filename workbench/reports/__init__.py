"""Report output: tables (CSV + Markdown), figures, Markdown/HTML reports, written atomically."""

from workbench.files import atomic_write_bytes, atomic_write_text
from workbench.reports.writer import ReportWriter, markdown_table

__all__ = ["ReportWriter", "atomic_write_bytes", "atomic_write_text", "markdown_table"]

"""Report output: tables (CSV + Markdown), figures, Markdown/HTML reports, written atomically."""

from workbench.reports.writer import ReportWriter, atomic_write_bytes, atomic_write_text, markdown_table

__all__ = ["ReportWriter", "atomic_write_bytes", "atomic_write_text", "markdown_table"]

"""The plan page (``plan.html``): a self-contained, offline HTML view of a plan and its
scan-plan document. See :mod:`pipescan.plotting.page.html`."""

from pipescan.plotting.page.html import PAGE_NAME, plan_page, write_plan_page

__all__ = ["PAGE_NAME", "plan_page", "write_plan_page"]

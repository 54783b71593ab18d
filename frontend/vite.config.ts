// The dashboard is served by the backend at "/" (one origin for page and API); in development
// `npm run dev` proxies /api to a backend on http://127.0.0.1:8000.
import { defineConfig, type Plugin } from "vitest/config";

/** A <link rel="prefetch"> for Plotly's chunk in index.html: the browser fetches it into its
 * cache beside the first requests, and src/plotly.ts imports it after the first verdict (a
 * dynamic import alone would fetch it only then). Not "modulepreload": that also compiles the
 * 1 MB chunk on the main thread before the page's own script runs (0.4-1 s at CPU ×4, on the
 * first verdict's path; bench/bench_frontend.py). */
function preloadPlotly(): Plugin {
  return {
    name: "orbitwright-preload-plotly",
    transformIndexHtml: {
      order: "post",
      handler(_html, ctx) {
        const chunk = Object.values(ctx.bundle ?? {}).find((c) => c.type === "chunk" && c.name.startsWith("plotly"));
        return chunk ? [{ tag: "link", attrs: { rel: "prefetch", crossorigin: "", href: `/${chunk.fileName}` }, injectTo: "head" }] : [];
      },
    },
  };
}

export default defineConfig({
  base: "/",
  plugins: [preloadPlotly()],
  build: { outDir: "dist", emptyOutDir: true, sourcemap: false, chunkSizeWarningLimit: 5000 },
  server: {
    proxy: { "/api": "http://127.0.0.1:8000" },
  },
  test: { include: ["test/**/*.test.ts"], environment: "node" },
});

// The dashboard is served by the backend at "/" (one origin for page and API); in development
// `npm run dev` proxies /api to a backend on http://127.0.0.1:8000.
import { defineConfig } from "vitest/config";

export default defineConfig({
  base: "/",
  build: { outDir: "dist", emptyOutDir: true, sourcemap: false, chunkSizeWarningLimit: 5000 },
  server: {
    proxy: { "/api": "http://127.0.0.1:8000" },
  },
  test: { include: ["test/**/*.test.ts"], environment: "node" },
});

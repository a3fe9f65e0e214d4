// Click a gallery figure to open it alone, at the largest resolution the build wrote (2x).
document.addEventListener("DOMContentLoaded", () => {
  document.querySelectorAll("img.sphx-glr-single-img, img.sphx-glr-multi-img").forEach((img) => {
    if (img.closest("a")) return;
    let href = img.getAttribute("src");
    const srcset = img.getAttribute("srcset");
    if (srcset) {
      const last = srcset.split(",").map((s) => s.trim().split(/\s+/)[0]).pop();
      if (last) href = last;
    }
    const link = document.createElement("a");
    link.href = href;
    link.title = "open the figure at full size";
    img.replaceWith(link);
    link.appendChild(img);
    img.style.cursor = "zoom-in";
  });
});
